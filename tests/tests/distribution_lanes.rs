//! NaN in, NaN out, lane by lane (docs/model.md §4): every unchecked distribution function,
//! evaluated on `simba::simd::WideF64x4` with one bad lane (a NaN or infinite entry of `J`, of the
//! load or of the weights, or the all-NaN `J` of an unreachable pose), returns a non-finite
//! number in every entry of that lane, and on the other lanes exactly what `f64` gives. SIMD
//! callers mask lanes by non-finiteness, so a finite number from a bad lane (the `[1, 1, 1]` and
//! `−1` that min-max once returned for an all-NaN `J`) would be taken for a result.

use kinegen::distribution::kernel::{
    geometric, max_abs, min_max, min_max_value, min_norm, null_space_basis, null_space_projector,
    null_vector, paper_weighted, weighted_pseudo_inverse,
};
use kinegen::nalgebra::{Const, SMatrix, SVector, Vector2};
use kinegen::task::TaskDim;
use kinegen::ParallelRobot;
use kinegen_tests::robots::Reference;
use proptest::prelude::*;
use simba::simd::{SimdValue, WideF64x4};
use std::f64::consts::PI;

/// What is wrong with the bad lane.
#[derive(Copy, Clone, Debug)]
enum Bad {
    /// `J` of an unreachable pose: every entry NaN.
    Unreachable,
    /// One entry of `J` (row, column) is this value.
    JEntry(usize, usize, f64),
    /// One entry of the load.
    Load(usize, f64),
    /// One weight of [`weighted_pseudo_inverse`].
    Weight(usize, f64),
}

fn bad<const N: usize, const M: usize>() -> impl Strategy<Value = Bad> {
    let value = prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
    prop_oneof![
        Just(Bad::Unreachable),
        (0..N, 0..M, value.clone()).prop_map(|(r, c, v)| Bad::JEntry(r, c, v)),
        (0..M, value.clone()).prop_map(|(p, v)| Bad::Load(p, v)),
        (0..N, value).prop_map(|(i, v)| Bad::Weight(i, v)),
    ]
}

/// One lane's inputs: `J`, the load, weights.
type Input<const N: usize, const M: usize> = (SMatrix<f64, N, M>, SVector<f64, M>, SVector<f64, N>);

fn input<const N: usize, const M: usize>() -> impl Strategy<Value = Input<N, M>> {
    let row = (0.0..2.0 * PI, 20.0..400.0f64, any::<bool>(), -100.0..100.0f64);
    (
        prop::collection::vec(row, N),
        prop::collection::vec(-10.0..10.0f64, M),
        prop::collection::vec(-3.0..3.0f64, N),
    )
        .prop_map(|(rows, f, w)| {
            let j = SMatrix::<f64, N, M>::from_fn(|i, k| {
                let (a, r, pos, m) = rows[i];
                [a.cos(), a.sin(), m][k] / if pos { r } else { -r }
            });
            (j, SVector::from_column_slice(&f), SVector::from_fn(|i, _| 10f64.powf(w[i])))
        })
}

fn spoil<const N: usize, const M: usize>(input: &mut Input<N, M>, bad: Bad) {
    match bad {
        Bad::Unreachable => {
            // What a generated Jacobian gives at a pose out of reach.
            let far = Reference.jacobian(&Vector2::<f64>::new(900.0, 0.0));
            assert!(far.iter().all(|v: &f64| v.is_nan()));
            input.0 = SMatrix::repeat(f64::NAN);
        }
        Bad::JEntry(r, c, v) => input.0[(r, c)] = v,
        Bad::Load(p, v) => input.1[p] = v,
        Bad::Weight(i, v) => input.2[i] = v,
    }
}

fn wide<const R: usize, const C: usize>(m: [&SMatrix<f64, R, C>; 4]) -> SMatrix<WideF64x4, R, C> {
    SMatrix::from_fn(|r, c| {
        WideF64x4::from([m[0][(r, c)], m[1][(r, c)], m[2][(r, c)], m[3][(r, c)]])
    })
}

/// Every output of every function, flattened: `(name, values)`. `uses` says which inputs the
/// function reads (`J`, load, weights), so that a bad load does not count against the projector.
type Outputs<T> = Vec<(&'static str, [bool; 3], Vec<T>)>;

fn outputs<T: kinegen::Real, const N: usize, const M: usize, const K: usize>(
    j: &SMatrix<T, N, M>,
    f: &SVector<T, M>,
    w: &SVector<T, N>,
) -> Outputs<T>
where
    Const<M>: TaskDim,
{
    let v = |m: &[T]| m.to_vec();
    let basis: SMatrix<T, N, K> = null_space_basis(j);
    let mut out = vec![
        ("min_norm", [true, true, false], v(min_norm(j, f).as_slice())),
        (
            "weighted_pseudo_inverse",
            [true, true, true],
            v(weighted_pseudo_inverse(j, f, w).as_slice()),
        ),
        ("paper_weighted", [true, true, false], v(paper_weighted(j, f).as_slice())),
        ("min_max", [true, true, false], v(min_max(j, f).as_slice())),
        ("min_max_value", [true, true, false], vec![min_max_value(j, f)]),
        ("max_abs", [true, true, false], vec![max_abs(&min_norm(j, f))]),
        ("max_abs of weights", [false, false, true], vec![max_abs(w)]),
        ("null_space_projector", [true, false, false], v(null_space_projector(j).as_slice())),
        ("null_space_basis", [true, false, false], v(basis.as_slice())),
    ];
    if N == 3 && M == 2 {
        let j3 = SMatrix::<T, 3, 2>::from_fn(|r, c| j[(r, c)]);
        out.push(("null_vector", [true, false, false], v(null_vector(&j3).as_slice())));
    }
    out
}

fn check_lanes<const N: usize, const M: usize, const K: usize>(
    mut lanes: Vec<Input<N, M>>,
    which: usize,
    bad: Bad,
) -> Result<(), TestCaseError>
where
    Const<M>: TaskDim,
{
    spoil(&mut lanes[which], bad);
    let touched = match bad {
        Bad::Unreachable | Bad::JEntry(..) => 0,
        Bad::Load(..) => 1,
        Bad::Weight(..) => 2,
    };
    let j = wide([&lanes[0].0, &lanes[1].0, &lanes[2].0, &lanes[3].0]);
    let f = wide([&lanes[0].1, &lanes[1].1, &lanes[2].1, &lanes[3].1]);
    let w = wide([&lanes[0].2, &lanes[1].2, &lanes[2].2, &lanes[3].2]);
    let got = outputs::<WideF64x4, N, M, K>(&j, &f, &w);
    for (l, (jl, fl, wl)) in lanes.iter().enumerate() {
        let scalar = outputs::<f64, N, M, K>(jl, fl, wl);
        for ((name, uses, lane_values), (_, _, want)) in got.iter().zip(&scalar) {
            let values: Vec<f64> = lane_values.iter().map(|v| v.extract(l)).collect();
            if l == which && uses[touched] {
                for (k, (v, s)) in values.iter().zip(want).enumerate() {
                    prop_assert!(!v.is_finite(), "{name}, bad lane {l} ({bad:?}), entry {k}: {v}");
                    prop_assert!(!s.is_finite(), "{name}, f64 with {bad:?}, entry {k}: {s}");
                }
            } else {
                for (k, (v, s)) in values.iter().zip(want).enumerate() {
                    prop_assert!(v == s, "{name}, good lane {l}, entry {k}: {v} vs f64 {s}");
                    prop_assert!(s.is_finite(), "{name}, lane {l}, entry {k}: {s}");
                }
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(kinegen_tests::proptest_config("distribution_lanes"))]

    #[test]
    fn one_bad_lane_3x2(lanes in prop::collection::vec(input::<3, 2>(), 4), which in 0..4usize, bad in bad::<3, 2>()) {
        check_lanes::<3, 2, 1>(lanes, which, bad)?;
    }

    #[test]
    fn one_bad_lane_4x2(lanes in prop::collection::vec(input::<4, 2>(), 4), which in 0..4usize, bad in bad::<4, 2>()) {
        check_lanes::<4, 2, 2>(lanes, which, bad)?;
    }

    #[test]
    fn one_bad_lane_4x3(lanes in prop::collection::vec(input::<4, 3>(), 4), which in 0..4usize, bad in bad::<4, 3>()) {
        check_lanes::<4, 3, 1>(lanes, which, bad)?;
    }

    #[test]
    fn one_bad_lane_5x3(lanes in prop::collection::vec(input::<5, 3>(), 4), which in 0..4usize, bad in bad::<5, 3>()) {
        check_lanes::<5, 3, 2>(lanes, which, bad)?;
    }

    /// The geometric method takes scalar types only; a bad entry in any of its inputs gives a
    /// non-finite number in every entry.
    #[test]
    fn geometric_nan_in_nan_out((j, f, _) in input::<4, 2>(), phi in prop::array::uniform4(0.3..PI - 0.3),
                                which in 0..5usize, k in 0..4usize, v in prop::sample::select(vec![f64::NAN, f64::INFINITY])) {
        let (mut j, mut f) = (j, f);
        let mut phi = SVector::<f64, 4>::from(phi);
        let mut u: [Vector2<f64>; 4] = core::array::from_fn(|i| Vector2::new(phi[i].cos(), phi[i].sin()));
        let mut a = SVector::<f64, 4>::repeat(200.0);
        let clean = geometric(&j, &f, &phi, &u, &a);
        prop_assert!(clean.iter().all(|t| t.is_finite()), "{clean}");
        match which {
            0 => j[(k, k % 2)] = v,
            1 => f[k % 2] = v,
            2 => phi[k] = v,
            3 => u[k][k % 2] = v,
            _ => a[k] = v,
        }
        let tau = geometric(&j, &f, &phi, &u, &a);
        prop_assert!(tau.iter().all(|t| !t.is_finite()), "input {which} spoilt: {tau}");
    }
}

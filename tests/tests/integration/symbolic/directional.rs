//! `ExprPool::directional`, the forward-mode sweep behind the dynamics' Coriolis term, against the
//! sum of the engine's partial derivatives and against central differences along the direction.

use kinegen_codegen::internals::expr::ExprPool;

#[test]
fn directional_derivatives_match_partials_and_differences() {
    let mut p = ExprPool::new();
    let (x, y, z) = (p.symbol("x"), p.symbol("y"), p.symbol("z"));
    let (u, v) = (p.symbol("u"), p.symbol("v"));
    // f = atan2(x·y, 1 + z²)·sqrt(x² + y²) + sin(x)/(y − 3), g = cos(z)·x³
    let xy = p.mul(x, y);
    let z2 = p.powi(z, 2);
    let one = p.constant(1.0);
    let den = p.add(one, z2);
    let angle = p.atan2(xy, den);
    let x2 = p.powi(x, 2);
    let y2 = p.powi(y, 2);
    let r2 = p.add(x2, y2);
    let r = p.sqrt(r2);
    let a = p.mul(angle, r);
    let sx = p.sin(x);
    let three = p.constant(3.0);
    let ym3 = p.sub(y, three);
    let b = p.div(sx, ym3);
    let f = p.add(a, b);
    let cz = p.cos(z);
    let x3 = p.powi(x, 3);
    let g = p.mul(cz, x3);
    // Direction (u, v, 0.5·u·v): seeds may be expressions, not only symbols.
    let half = p.constant(0.5);
    let uv = p.mul(u, v);
    let w = p.mul(half, uv);
    let seeds =
        [(p.as_symbol(x).unwrap(), u), (p.as_symbol(y).unwrap(), v), (p.as_symbol(z).unwrap(), w)];
    let d = p.directional(&[f, g], &seeds);
    for (point, dir) in [([0.7, -1.3, 0.4], [0.3, 1.1]), ([2.0, 0.5, -1.0], [-0.8, 0.25])] {
        let values = [point[0], point[1], point[2], dir[0], dir[1]];
        let wv = 0.5 * dir[0] * dir[1];
        for (e, de) in [(f, d[0]), (g, d[1])] {
            let got = p.eval(de, &values);
            let partials = [x, y, z].map(|s| p.diff(e, s));
            let sum = p.eval(partials[0], &values) * dir[0]
                + p.eval(partials[1], &values) * dir[1]
                + p.eval(partials[2], &values) * wv;
            assert!((got - sum).abs() <= 1e-13 * (1.0 + sum.abs()), "{got} vs Σ partials {sum}");
            let h = 1e-6;
            let at = |t: f64| {
                p.eval(
                    e,
                    &[point[0] + t * dir[0], point[1] + t * dir[1], point[2] + t * wv, 0.0, 0.0],
                )
            };
            let cd = (at(h) - at(-h)) / (2.0 * h);
            assert!((got - cd).abs() <= 1e-7 * (1.0 + cd.abs()), "{got} vs central {cd}");
        }
    }
}

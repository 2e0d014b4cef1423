//! The parameter section of the bench: its two rows exist, the generated derivatives agree with
//! the central differences it times them against (to 1e-7 of the largest entry: h = 1e-4 mm
//! gives about 1e-10 for R0's 200 mm links), and the counts come from the generator.

use kinegen_bench::cases::Inputs;
use kinegen_bench::parameters::{counts, measure};
use kinegen_bench::Options;

#[test]
fn rows_agree_with_differences() {
    let section = measure(&Inputs::new(), &Options::quick());
    assert_eq!(section.rows.len(), 2);
    for r in &section.rows {
        assert!(r.agreement < 1e-7, "{}: {:e}", r.function, r.agreement);
        assert!(r.generated_ns > 0.0 && r.differences_ns > 0.0);
        assert_eq!(r.sqrt, 3, "{}: one square root per chain", r.function);
    }
    let [a, b] = counts();
    assert!(a.total() > 0 && b.total() > a.total());
}

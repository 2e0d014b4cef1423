//! Times the generator on R0 and on a six-chain robot and prints its operation counts:
//! `cargo run --release -p kinegen-codegen --features internals --example opcounts`.

use std::time::Instant;

use kinegen_codegen::derive::expand;

const R0: &str = r#"
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left")]
pub struct Reference;
"#;

const SIX: &str = r#"
#[robot(task = "pose")]
#[chain(base = [300.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [60.0, 0.0])]
#[chain(base = [150.0, 259.8], proximal = 200.0, distal = 200.0, elbow = "right", platform = [30.0, 52.0])]
#[chain(base = [-150.0, 259.8], proximal = 200.0, distal = 200.0, elbow = "left", platform = [-30.0, 52.0])]
#[chain(base = [-300.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "right", platform = [-60.0, 0.0])]
#[chain(base = [-150.0, -259.8], proximal = 200.0, distal = 200.0, elbow = "left", platform = [-30.0, -52.0])]
#[chain(base = [150.0, -259.8], proximal = 200.0, distal = 200.0, elbow = "right", platform = [30.0, -52.0])]
pub struct Six;
"#;

fn main() {
    for (name, src) in [("R0", R0), ("six-chain pose robot", SIX)] {
        let tokens: proc_macro2::TokenStream = src.parse().expect("tokens");
        // The median of a few expansions, the first one included in the spread.
        let mut times: Vec<f64> = (0..5)
            .map(|_| {
                let t = Instant::now();
                let out = expand(tokens.clone());
                std::hint::black_box(out);
                t.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        times.sort_by(f64::total_cmp);
        println!(
            "{name}: expansion {:.1} ms (median of 5; min {:.1}, max {:.1})",
            times[2], times[0], times[4]
        );
        let input: syn::DeriveInput = syn::parse_str(src).expect("derive input");
        let robot =
            kinegen_codegen::internals::front::derive::parse_robot(&input).expect("valid robot");
        for f in kinegen_codegen::internals::generate::functions(&robot) {
            println!("  {:22} {}", f.method.name, f.counts());
        }
    }
}

//! A user's build script as a program, for `tests/build_script.rs`: `main` compiles the
//! description named on the command line exactly as `examples/haptic-shift/build.rs` does, so
//! the test can run it on a bad file and read what Cargo would read.

fn main() {
    if let Some(path) = std::env::args_os().nth(1) {
        kinegen_codegen::build::compile_robot_or_report(path);
    }
}

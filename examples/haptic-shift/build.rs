fn main() {
    if let Err(e) = kinegen_codegen::build::compile_robot("robot.toml") {
        // A description mistake is reported as file:line:column and stops the build.
        panic!("{e}");
    }
}

//! Compiles the TOML robots the integration tests include, the way a user's build script does.

fn main() {
    for file in ["fixtures/toml/platform_param.toml"] {
        if let Err(e) = kinegen_codegen::build::compile_robot(file) {
            panic!("{e}");
        }
    }
}

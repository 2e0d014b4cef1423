//! Compiles the TOML robots the integration tests (and the guide's doctests) include, the way
//! a user's build script does.

fn main() {
    for file in ["fixtures/toml/platform_param.toml", "fixtures/toml/adjustable.toml"] {
        kinegen_codegen::build::compile_robot_or_report(file);
    }
}

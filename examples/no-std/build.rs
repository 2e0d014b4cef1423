fn main() {
    if let Err(e) = kinegen_codegen::build::compile_robot("pair.toml") {
        panic!("{e}");
    }
}

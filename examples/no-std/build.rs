fn main() {
    kinegen_codegen::build::compile_robot_or_report("pair.toml");
}

fn main() {
    // A mistake in robot.toml fails the build with `robot.toml:line:column: message` errors.
    kinegen_codegen::build::compile_robot_or_report("robot.toml");
}

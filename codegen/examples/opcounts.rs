fn main() {
    let src = r#"
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left")]
pub struct Reference;
"#;
    let input: syn::DeriveInput = syn::parse_str(src).unwrap();
    let t = std::time::Instant::now();
    let robot = kinegen_codegen::attr::parse_robot(&input).unwrap();
    let toks = kinegen_codegen::generate::generate_impl(&robot).unwrap();
    println!("expand {:?}", t.elapsed());
    for f in kinegen_codegen::generate::functions(&robot) {
        println!("{:22} {}", f.name, f.counts());
    }
    if std::env::args().nth(1).is_some() {
        println!("{}", kinegen_codegen::emit::format_file(&toks));
    }
}

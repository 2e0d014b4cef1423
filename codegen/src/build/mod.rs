//! The build-script API: compile a TOML robot description into Rust in `OUT_DIR`, the way
//! `prost-build` does for protobuf files.
//!
//! ```no_run
//! // build.rs: `fn main` calls
//! kinegen_codegen::build::compile_robot_or_report("robot.toml");
//! ```
//! and in the crate (the file is named after the robot, in snake case):
//! ```ignore
//! include!(concat!(env!("OUT_DIR"), "/haptic_shift.rs"));
//! ```
//!
//! # The description
//! The same keys as the derive's attributes, with the same units (the documentation of
//! `kinegen::Robot` lists every one; the repository's `docs/model.md` §7), checked by the same
//! validation, so a mistake gets the same message in either syntax:
//!
//! ```toml
//! name = "HapticShift"      # the Rust type the code is generated for
//! task = "point"            # optional; "point" (default) or "pose" (a moving platform)
//!
//! [[chain]]                 # one table per chain, in actuator order
//! base = [0.0, 0.0]         # A_i in mm
//! proximal = 200.0          # a_i in mm
//! distal = 200.0            # b_i in mm
//! elbow = "left"            # or "right"
//! # platform = [cx, cy]     # pose task only: the attachment point in the platform frame, mm
//! ```
//!
//! Any number may instead be a string holding an `f64` expression on `self`, a runtime
//! parameter read from the robot value once per call: `proximal = "self.a[0]"`,
//! `base = "self.bases[1]"` (an `[f64; 2]`) or `base = ["self.x0", 0.0]`. A robot with runtime
//! parameters declares its own struct, with the fields its expressions read, next to the
//! `include!`; for an all-literal robot the generated file declares a unit struct.
//!
//! Mistakes come back as [`crate::Error::Description`], every one at once, each with its line
//! and column, and with a "did you mean" for a misspelt key, table or choice.
//! [`compile_robot_or_report`] (or [`crate::Error::report_to_cargo`] after a [`Builder`])
//! hands them to Cargo as `cargo::error=` instructions: the build fails with
//! `robot.toml:line:column: message` lines and no panic.
//!
//! # Evaluating a description without compiling it
//! The `kinegen-interp` crate reads the same description and runs every generated method's
//! straight-line program as a tape, for tools that meet a robot only at run time.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use proc_macro2::TokenStream;
use quote::{quote, ToTokens};
use syn::ext::IdentExt;

use crate::error::Error;

use crate::generate::{functions, generate_impl};
use crate::lower::OpCounts;
use crate::model::{Robot, ValidRobot};

/// Compiles `path` with the default [`Builder`] and returns the file written.
///
/// A build script usually wants [`compile_robot_or_report`] instead, which turns a mistake into
/// clean compiler-style errors rather than a panic.
///
/// # Errors
/// As [`Builder::compile`].
///
/// # Example
/// ```no_run
/// let out = kinegen_codegen::build::compile_robot("robot.toml");
/// ```
pub fn compile_robot(path: impl AsRef<Path>) -> Result<PathBuf, Error> {
    Builder::new().compile(path)
}

/// The one call a `build.rs` needs: compiles `path` with the default [`Builder`] and, on a
/// mistake, reports every problem to Cargo ([`Error::report_to_cargo`]) and returns `None`.
///
/// Cargo then fails the build after the script returns and prints each problem as a compiler
/// would, with no panic:
///
/// ```text
/// error: haptic-shift@0.1.0: robot.toml:7:10: `distal` must be a finite length > 0 mm, found -5
/// error: build script logged errors
/// ```
///
/// # Example
/// ```no_run
/// // build.rs: `fn main` calls
/// kinegen_codegen::build::compile_robot_or_report("robot.toml");
/// ```
pub fn compile_robot_or_report(path: impl AsRef<Path>) -> Option<PathBuf> {
    compile_robot(path).map_err(|e| e.report_to_cargo()).ok()
}

/// Configures code generation from a description file. Setters take `&mut self` and return
/// `&mut Self`, so calls chain.
#[derive(Clone, Debug)]
pub struct Builder {
    out_dir: Option<PathBuf>,
    runtime_path: String,
    type_name: Option<String>,
    format: bool,
    emit_rerun: bool,
}

impl Default for Builder {
    fn default() -> Self {
        Self::new()
    }
}

impl Builder {
    /// The defaults: output in `OUT_DIR`, runtime at `::kinegen`, the type name from the file,
    /// formatted output, `cargo:rerun-if-changed` printed.
    pub fn new() -> Self {
        Builder {
            out_dir: None,
            runtime_path: Robot::DEFAULT_RUNTIME_PATH.to_string(),
            type_name: None,
            format: true,
            emit_rerun: true,
        }
    }

    /// Writes into `dir` instead of `OUT_DIR`.
    pub fn out_dir(&mut self, dir: impl Into<PathBuf>) -> &mut Self {
        self.out_dir = Some(dir.into());
        self
    }

    /// The path of the runtime crate in generated code (default `::kinegen`), for crates that
    /// rename or re-export it.
    pub fn runtime_path(&mut self, path: impl Into<String>) -> &mut Self {
        self.runtime_path = path.into();
        self
    }

    /// Overrides the type name given by the file's `name`.
    pub fn type_name(&mut self, name: impl Into<String>) -> &mut Self {
        self.type_name = Some(name.into());
        self
    }

    /// Formats the output with prettyplease (default on; needs the `format` feature, otherwise
    /// the output is one long line of tokens).
    pub fn format(&mut self, on: bool) -> &mut Self {
        self.format = on;
        self
    }

    /// Whether to print `cargo:rerun-if-changed` for the inputs (default on; off for tools).
    pub fn emit_rerun_if_changed(&mut self, on: bool) -> &mut Self {
        self.emit_rerun = on;
        self
    }

    /// Reads and validates the description at `path` into the model (an unstable internal
    /// type: tests and tools only).
    ///
    /// # Errors
    /// As [`Builder::generate_to_string`].
    #[cfg(feature = "internals")]
    pub fn load(&self, path: impl AsRef<Path>) -> Result<ValidRobot, Error> {
        self.load_valid(path.as_ref())
    }

    fn load_valid(&self, path: &Path) -> Result<ValidRobot, Error> {
        let source = fs::read_to_string(path)
            .map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
        let mut robot = crate::front::toml::parse_robot(&source, path)?;
        let runtime_path =
            syn::parse_str::<syn::Path>(&self.runtime_path).map_err(|e| Error::Option {
                option: "runtime_path",
                message: format!("`{}` is not a Rust path: {e}", self.runtime_path),
            })?;
        robot.set_runtime_path(runtime_path.to_token_stream());
        if let Some(name) = &self.type_name {
            let ident = crate::front::type_name(name).ok_or_else(|| Error::Option {
                option: "type_name",
                message: format!("`{name}` is not a Rust type name"),
            })?;
            robot.rename(ident);
        }
        Ok(robot)
    }

    /// The generated code for `path` as a string, starting with an `@generated` header.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be read, [`Error::Description`] with every mistake in it
    /// (each with line and column), [`Error::Option`] for a runtime path or type name that is not
    /// Rust.
    pub fn generate_to_string(&self, path: impl AsRef<Path>) -> Result<String, Error> {
        self.generate(path.as_ref()).map(|(_, code)| code)
    }

    /// The operation counts of every generated method for `path`, as `kinegen generate --stats`
    /// prints them.
    ///
    /// # Errors
    /// As [`Builder::generate_to_string`].
    pub fn stats(&self, path: impl AsRef<Path>) -> Result<Stats, Error> {
        let robot = self.load_valid(path.as_ref())?;
        Ok(Stats {
            name: robot.name.unraw().to_string(),
            task: robot.task.as_str(),
            chains: robot.chains.len(),
            methods: functions(&robot)
                .into_iter()
                .map(|f| MethodStats { name: f.method.name, counts: f.counts() })
                .collect(),
        })
    }

    fn generate(&self, path: &Path) -> Result<(ValidRobot, String), Error> {
        let robot = self.load_valid(path)?;
        let tokens = robot_tokens(&robot);
        let file_name = path
            .file_name()
            .map_or_else(|| path.display().to_string(), |f| f.to_string_lossy().into_owned());
        let mut header = format!(
            "// @generated by kinegen-codegen from {file_name}: do not edit by hand.\n\
             // Regenerate by building the crate (build.rs) or with `kinegen generate`.\n"
        );
        if robot.has_runtime_values() {
            // Where rustc's "cannot find type" points when the user has not declared it.
            let name = robot.name.unraw();
            header += &format!(
                "// `{name}` reads values at run time (`self.` in {file_name}), so this file does \
                 not declare it:\n// declare `struct {name}` with the fields those expressions \
                 read, next to the `include!`.\n"
            );
        }
        header.push('\n');
        let code = header + &self.render(&tokens);
        Ok((robot, code))
    }

    /// Generates code for `path` and writes it to `<out_dir>/<snake_case name>.rs`, only if the
    /// content changed (so dependants are not rebuilt needlessly). Prints
    /// `cargo:rerun-if-changed=<path>`. Returns the file written (or kept).
    ///
    /// # Errors
    /// As [`Builder::generate_to_string`], [`Error::NoOutDir`] outside a build script without
    /// [`out_dir`](Builder::out_dir), [`Error::OutputClash`] when another robot of this build
    /// script already wrote the same file, and [`Error::Io`] if the file cannot be written.
    pub fn compile(&self, path: impl AsRef<Path>) -> Result<PathBuf, Error> {
        let path = path.as_ref();
        if self.emit_rerun {
            println!("cargo:rerun-if-changed={}", path.display());
        }
        let (robot, code) = self.generate(path)?;
        let name = robot.name.unraw().to_string();
        let dir = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR").map(PathBuf::from).ok_or(Error::NoOutDir)?,
        };
        let out = dir.join(format!("{}.rs", snake_case(&name)));
        claim(&out, path, &name)?;
        let unchanged = fs::read_to_string(&out).is_ok_and(|old| old == code);
        if !unchanged {
            fs::create_dir_all(&dir).map_err(|source| Error::Io { path: dir.clone(), source })?;
            fs::write(&out, code).map_err(|source| Error::Io { path: out.clone(), source })?;
        }
        Ok(out)
    }

    fn render(&self, tokens: &TokenStream) -> String {
        #[cfg(feature = "format")]
        if self.format {
            return crate::emit::format_file(tokens);
        }
        tokens.to_string() + "\n"
    }
}

/// What [`Builder::stats`] reports: the robot and the operation counts of each method.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct Stats {
    /// The type name.
    pub name: String,
    /// `"point"` or `"pose"`.
    pub task: &'static str,
    /// The number of chains.
    pub chains: usize,
    /// One entry per generated method, in the order of the runtime trait.
    pub methods: Vec<MethodStats>,
}

/// The operation counts of one generated method.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct MethodStats {
    /// The method name, e.g. `jacobian`.
    pub name: &'static str,
    /// Its operations per call.
    pub counts: OpCounts,
}

/// The items for a robot from a description: a unit struct when every value is a literal (a
/// robot with runtime parameters declares its own struct with the fields it reads), then the
/// `impl`.
fn robot_tokens(robot: &ValidRobot) -> TokenStream {
    let decl = if robot.has_runtime_values() {
        TokenStream::new()
    } else {
        let name = &robot.name;
        let doc = format!(
            " A planar parallel robot with {} RRR chains, generated by kinegen.",
            robot.chains.len()
        );
        quote! {
            #[doc = #doc]
            #[derive(
                ::core::clone::Clone,
                ::core::marker::Copy,
                ::core::fmt::Debug,
                ::core::default::Default,
                ::core::cmp::PartialEq,
                ::core::cmp::Eq,
            )]
            pub struct #name;
        }
    };
    let imp = generate_impl(robot);
    quote!(#decl #imp)
}

/// The output files this process has written, with the description and type behind each.
static WRITTEN: Mutex<BTreeMap<PathBuf, (PathBuf, String)>> = Mutex::new(BTreeMap::new());

/// Records that `out` holds the code of type `name` from `input`.
///
/// # Errors
/// [`Error::OutputClash`] when another description or type already wrote `out` in this build
/// script: two names with one snake-case form (`HapticShift`, `hapticShift`) would otherwise
/// overwrite each other without a word.
fn claim(out: &Path, input: &Path, name: &str) -> Result<(), Error> {
    // A poisoned lock only means another compile panicked; the map itself is still sound.
    let mut written = WRITTEN.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    match written.get(out) {
        Some((first, first_name)) if first != input || first_name != name => {
            Err(Error::OutputClash {
                out: out.to_path_buf(),
                first: first.clone(),
                first_name: first_name.clone(),
                second: input.to_path_buf(),
                second_name: name.to_string(),
            })
        }
        _ => {
            written.insert(out.to_path_buf(), (input.to_path_buf(), name.to_string()));
            Ok(())
        }
    }
}

/// `HapticShift` → `haptic_shift`.
fn snake_case(name: &str) -> String {
    let mut out = String::new();
    for (i, ch) in name.chars().enumerate() {
        if ch.is_uppercase() {
            if i > 0 {
                out.push('_');
            }
            out.extend(ch.to_lowercase());
        } else {
            out.push(ch);
        }
    }
    out
}

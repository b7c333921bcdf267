//! The `swarmseg` command-line tool; everything lives in the library `swarmseg-cli` so tests
//! can drive it in-process.

fn main() {
    swarmseg_cli::join_global_pool();
    let code = swarmseg_cli::main_with(
        std::env::args_os(),
        &mut std::io::stdout(),
        &mut std::io::stderr(),
    );
    std::process::exit(code);
}

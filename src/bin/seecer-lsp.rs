//! `seecer-lsp --stdio`: the language server for annotated CPL (see `seecer::lsp`).

fn usage() -> ! {
    eprintln!("usage: seecer-lsp --stdio [--log-file PATH] | --version");
    std::process::exit(3)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mut stdio = false;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--stdio" => stdio = true,
            "--version" | "-V" => {
                println!("seecer-lsp {}", env!("CARGO_PKG_VERSION"));
                return;
            }
            "--log-file" => {
                let Some(p) = args.next() else { usage() };
                match std::fs::OpenOptions::new().create(true).append(true).open(&p) {
                    Ok(f) => seecer::lsp::log::set_file(f),
                    Err(e) => {
                        eprintln!("seecer-lsp: cannot open log file `{p}`: {e}");
                        std::process::exit(3)
                    }
                }
            }
            "--help" | "-h" => {
                println!("usage: seecer-lsp --stdio [--log-file PATH] | --version");
                return;
            }
            _ => usage(),
        }
    }
    if !stdio {
        usage()
    }
    let code = seecer::lsp::run_stdio();
    // Worker threads (verifications, the blocking stdin reader) end with the process.
    std::process::exit(code)
}

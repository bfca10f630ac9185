//! `smolpbd-defmt-decode ELF < frames`: prints each defmt frame of the stream on stdin as
//! `LEVEL message`, with the format strings from the ELF's `.defmt` table (what
//! `defmt-print -e ELF --log-format '{L} {s}'` prints). Exit status 1 on a malformed frame or an
//! ELF without defmt data.
use std::io::Read;

fn main() {
    let elf = std::env::args().nth(1).expect("usage: smolpbd-defmt-decode ELF < frames");
    let bytes = std::fs::read(&elf).unwrap_or_else(|e| panic!("{elf}: {e}"));
    let table = match defmt_decoder::Table::parse(&bytes) {
        Ok(Some(t)) => t,
        Ok(None) => {
            eprintln!("{elf}: no .defmt data");
            std::process::exit(1)
        }
        Err(e) => {
            eprintln!("{elf}: {e}");
            std::process::exit(1)
        }
    };
    let mut input = Vec::new();
    std::io::stdin().read_to_end(&mut input).expect("stdin");
    let mut decoder = table.new_stream_decoder();
    decoder.received(&input);
    loop {
        match decoder.decode() {
            Ok(frame) => {
                let level = frame.level().map_or("PRINT".to_string(), |l| l.as_str().to_uppercase());
                println!("{level} {}", frame.display_message());
            }
            Err(defmt_decoder::DecodeError::UnexpectedEof) => break,
            Err(defmt_decoder::DecodeError::Malformed) => {
                eprintln!("malformed defmt frame");
                std::process::exit(1)
            }
        }
    }
}

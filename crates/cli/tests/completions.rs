//! `monorail-vbi completions <shell>`: a completion script generated from
//! the CLI's own definition (clap_complete), naming every subcommand and
//! the flags of `run`; an unknown shell is a usage error (exit status 2).

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_monorail-vbi");

#[test]
fn completion_scripts_name_the_subcommands_and_flags() {
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let o = Command::new(BIN)
            .args(["completions", shell])
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{shell}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let script = String::from_utf8(o.stdout).unwrap();
        for word in [
            "check",
            "modes",
            "run",
            "sweep",
            "comfort",
            "profile",
            "fail-on-limit",
            "mcap-rate-hz",
        ] {
            assert!(script.contains(word), "{shell} script lacks {word}");
        }
    }
    let o = Command::new(BIN)
        .args(["completions", "tcsh"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

//! `overtake serve`: MIME types, the served-root boundary, a busy port and bad flags.
#![cfg(not(target_arch = "wasm32"))] // reads files and spawns processes: native only

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_overtake");

struct Server {
    child: Child,
    port: u16,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A fresh folder `site/` with a page and a wasm file, and `secret.txt` beside it (outside).
fn site(tag: &str) -> PathBuf {
    let base = std::env::temp_dir().join(format!("overtake-serve-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let site = base.join("site");
    std::fs::create_dir_all(site.join("www")).unwrap();
    std::fs::write(site.join("index.html"), "<!doctype html><title>t</title>").unwrap();
    std::fs::write(site.join("www/m.wasm"), b"\0asm\x01\0\0\0").unwrap();
    std::fs::write(base.join("secret.txt"), "outside the root").unwrap();
    site
}

fn start(root: &PathBuf) -> Server {
    let mut child = Command::new(BIN)
        .args(["serve", "--port", "0", "--root"])
        .arg(root)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).unwrap();
    let port =
        line.rsplit(':').next().unwrap().trim_end_matches(|c: char| !c.is_ascii_digit()).parse().unwrap();
    Server { child, port }
}

/// Sends a raw GET for `target` and returns (status, content type, body).
fn get(port: u16, target: &str) -> (u16, String, Vec<u8>) {
    let mut stream = TcpStream::connect(("127.0.0.1", port)).unwrap();
    write!(stream, "GET {target} HTTP/1.1\r\nHost: localhost\r\n\r\n").unwrap();
    let mut raw = Vec::new();
    stream.read_to_end(&mut raw).unwrap();
    let split = raw.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
    let head = String::from_utf8_lossy(&raw[..split]).to_string();
    let status = head.split_whitespace().nth(1).unwrap().parse().unwrap();
    let mime = head.lines().find_map(|l| l.strip_prefix("Content-Type: ")).unwrap_or_default().to_owned();
    (status, mime, raw[split + 4..].to_vec())
}

#[test]
fn serves_files_with_their_mime_types() {
    let server = start(&site("mime"));
    let (status, mime, body) = get(server.port, "/");
    assert_eq!((status, mime.as_str()), (200, "text/html; charset=utf-8"));
    assert!(body.starts_with(b"<!doctype html>"));
    let (status, mime, body) = get(server.port, "/www/m.wasm?v=1");
    assert_eq!((status, mime.as_str()), (200, "application/wasm"));
    assert_eq!(&body[..4], b"\0asm");
    assert_eq!(get(server.port, "/nope.js").0, 404);
}

#[test]
fn refuses_paths_outside_the_root() {
    let root = site("escape");
    #[cfg(unix)]
    std::os::unix::fs::symlink(root.join("../secret.txt"), root.join("link.txt")).unwrap();
    let server = start(&root);
    for target in
        ["/../secret.txt", "/www/../../secret.txt", "/%2e%2e/secret.txt", "/www/%2E%2E/%2e%2e/secret.txt"]
    {
        let (status, _, body) = get(server.port, target);
        assert_eq!(status, 403, "{target}");
        assert!(!String::from_utf8_lossy(&body).contains("outside the root"), "{target}");
    }
    #[cfg(unix)]
    assert_eq!(get(server.port, "/link.txt").0, 403, "a symlink out of the root is refused");
}

#[test]
fn busy_port_is_reported_and_exits_non_zero() {
    let taken = TcpListener::bind("127.0.0.1:0").unwrap();
    let port = taken.local_addr().unwrap().port().to_string();
    let out =
        Command::new(BIN).args(["serve", "--port", &port, "--root"]).arg(site("busy")).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&format!("port {port} on 127.0.0.1 is already in use")), "{err}");
}

#[test]
fn bad_flags_exit_with_code_two_and_name_the_flag() {
    for (args, needle) in [
        (vec!["serve", "--port", "eighty"], "--port `eighty` is not a port number"),
        (vec!["serve", "--bind", "localhost:1"], "--bind `localhost:1` is not an IP address"),
        (vec!["serve", "--colour", "red"], "unknown option `--colour`"),
        (vec!["serve", "--root", "/definitely/not/here"], "--root `/definitely/not/here` cannot be opened"),
        (vec!["fly"], "unknown command `fly`"),
    ] {
        let out = Command::new(BIN).args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "one-line error: {err}");
    }
}

//! `overtake serve`: a small static file server for the page, loopback by default.
//!
//! One thread a connection, `Connection: close` after every response, GET and HEAD only.
//! Paths are percent-decoded, `..` segments refused and the resolved file must lie inside the
//! canonical root, so nothing outside the served folder is reachable (symlinks included).

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{IpAddr, SocketAddr, TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::time::Duration;

use crate::args::{self, Spec};
use crate::failure::Failure;

const SPEC: Spec = Spec { options: &["port", "bind", "root"], flags: &[] };
const DEFAULT_PORT: u16 = 8000;
const MAX_HEADER_BYTES: usize = 16 * 1024;
const IO_TIMEOUT: Duration = Duration::from_secs(10);

/// Runs `overtake serve` with the arguments after the subcommand name.
pub fn main(argv: &[String]) -> Result<(), Failure> {
    let parsed = args::parse("serve", argv, &SPEC)?;
    let port: u16 = parsed.parse_or("port", DEFAULT_PORT, "a port number (0-65535)")?;
    let bind: IpAddr = parsed.parse_or("bind", IpAddr::from([127, 0, 0, 1]), "an IP address")?;
    let root_arg = parsed.value("root").unwrap_or(".");
    let root = std::fs::canonicalize(root_arg)
        .map_err(|e| Failure::usage(format!("serve: --root `{root_arg}` cannot be opened: {e}")))?;
    if !root.is_dir() {
        return Err(Failure::usage(format!("serve: --root `{root_arg}` is not a folder")));
    }
    let addr = SocketAddr::new(bind, port);
    let listener = TcpListener::bind(addr).map_err(|e| {
        if e.kind() == std::io::ErrorKind::AddrInUse {
            Failure::runtime(format!(
                "serve: port {port} on {bind} is already in use; pick another with --port"
            ))
        } else {
            Failure::runtime(format!("serve: cannot listen on {addr}: {e}"))
        }
    })?;
    let local = listener.local_addr().map_err(|e| Failure::runtime(format!("serve: {e}")))?;
    println!("serving {} on http://{local}/ (Ctrl-C stops)", root.display());
    for stream in listener.incoming() {
        let Ok(stream) = stream else { continue };
        let root = root.clone();
        std::thread::spawn(move || {
            // A client that hangs up mid-response is not the server's problem.
            let _ = handle(stream, &root);
        });
    }
    Ok(())
}

fn handle(mut stream: TcpStream, root: &Path) -> std::io::Result<()> {
    stream.set_read_timeout(Some(IO_TIMEOUT))?;
    stream.set_write_timeout(Some(IO_TIMEOUT))?;
    let mut reader = BufReader::new(stream.try_clone()?.take(MAX_HEADER_BYTES as u64));
    let mut request_line = String::new();
    reader.read_line(&mut request_line)?;
    // Drain the headers; the server needs none of them.
    loop {
        let mut line = String::new();
        if reader.read_line(&mut line)? == 0 || line == "\r\n" || line == "\n" {
            break;
        }
    }
    let mut parts = request_line.split_whitespace();
    let (method, target) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
    let head_only = method == "HEAD";
    if method != "GET" && !head_only {
        return respond(&mut stream, 405, "text/plain; charset=utf-8", b"method not allowed\n", false);
    }
    match resolve(root, target) {
        Ok(path) => match std::fs::read(&path) {
            Ok(body) => respond(&mut stream, 200, mime_type(&path), &body, head_only),
            Err(_) => respond(&mut stream, 404, "text/plain; charset=utf-8", b"not found\n", head_only),
        },
        Err(status) => {
            let body: &[u8] = if status == 403 { b"forbidden\n" } else { b"not found\n" };
            respond(&mut stream, status, "text/plain; charset=utf-8", body, head_only)
        }
    }
}

/// Maps a request target to a file inside `root`, or the HTTP status to answer with.
fn resolve(root: &Path, target: &str) -> Result<PathBuf, u16> {
    let path = target.split(['?', '#']).next().unwrap_or("");
    let decoded = percent_decode(path).ok_or(400u16)?;
    if !decoded.starts_with('/') || decoded.contains('\0') || decoded.contains('\\') {
        return Err(400);
    }
    let mut relative = PathBuf::new();
    for segment in decoded.split('/').filter(|s| !s.is_empty() && *s != ".") {
        if segment == ".." {
            return Err(403);
        }
        relative.push(segment);
    }
    let mut candidate = root.join(&relative);
    if candidate.is_dir() {
        candidate.push("index.html");
    }
    let canonical = std::fs::canonicalize(&candidate).map_err(|_| 404u16)?;
    if !canonical.starts_with(root) {
        return Err(403);
    }
    if !canonical.is_file() {
        return Err(404);
    }
    Ok(canonical)
}

fn percent_decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// The Content-Type for a file, by extension; browsers refuse streaming wasm compilation
/// unless `.wasm` is served as `application/wasm`.
fn mime_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "css" => "text/css; charset=utf-8",
        "json" => "application/json",
        "wasm" => "application/wasm",
        "csv" => "text/csv; charset=utf-8",
        "svg" => "image/svg+xml",
        "png" => "image/png",
        "ico" => "image/x-icon",
        "txt" | "md" => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}

fn respond(
    stream: &mut TcpStream,
    status: u16,
    mime: &str,
    body: &[u8],
    head_only: bool,
) -> std::io::Result<()> {
    let reason = match status {
        200 => "OK",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        _ => "Method Not Allowed",
    };
    let header = format!(
        "HTTP/1.1 {status} {reason}\r\nContent-Type: {mime}\r\nContent-Length: {}\r\n\
         Cache-Control: no-cache\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(header.as_bytes())?;
    if !head_only {
        stream.write_all(body)?;
    }
    stream.flush()
}

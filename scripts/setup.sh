# Shared by scripts/serve and scripts/test: installs what is missing, quietly when present.
# Sourced, not run. Every step is idempotent and checks before it installs.

WASM_BINDGEN_VERSION=0.2.130
WASM_TARGET=wasm32-unknown-unknown
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

step() { printf '\n== %s\n' "$*"; }

ensure_wasm_target() {
  rustup target list --installed | grep -qx "$WASM_TARGET" && return 0
  step "installing the $WASM_TARGET Rust target"
  rustup target add "$WASM_TARGET"
}

# Prebuilt downloads are unreachable here, so the CLI is built from crates.io (about 5 min).
# No --locked: one of its locked dependencies is not on the reachable registry.
ensure_wasm_bindgen() {
  if wasm-bindgen --version 2>/dev/null | grep -q " $WASM_BINDGEN_VERSION\$" &&
     command -v wasm-bindgen-test-runner >/dev/null; then
    return 0
  fi
  step "building wasm-bindgen-cli $WASM_BINDGEN_VERSION from source (about 5 minutes)"
  cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION"
}

ensure_chromium() {
  command -v chromium >/dev/null && return 0
  step "installing Debian chromium (for the page tests)"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq chromium
}

ensure_node_modules() {
  if [ -f "$ROOT/node_modules/playwright-core/package.json" ]; then
    return 0
  fi
  step "installing playwright-core from package-lock.json"
  (cd "$ROOT" && npm ci --no-audit --no-fund)
}

# Builds the wasm release and generates the ES-module bindings into www/pkg (git-ignored).
build_page() {
  step "building the wasm module (release)"
  (cd "$ROOT" && cargo build --release --target "$WASM_TARGET" --lib)
  wasm-bindgen --target web --out-dir "$ROOT/www/pkg" \
    "${CARGO_TARGET_DIR:-$ROOT/target}/$WASM_TARGET/release/overtake.wasm"
}

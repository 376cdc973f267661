# The same checks as the project's own CI: .ci/run installs what it needs (apt, npm, pip),
# then runs fmt, clippy, the docs, the README's test command, the SciPy fixtures and the
# web page's build and browser tests.
name: ci
on:
  push:
  pull_request:
jobs:
  ci:
    runs-on: ubuntu-24.04
    timeout-minutes: 90
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
        with:
          components: rustfmt, clippy
          targets: wasm32-unknown-unknown
      - uses: Swatinem/rust-cache@v2
      - name: .ci/run
        run: sudo --preserve-env=PATH,HOME,CARGO_HOME,RUSTUP_HOME bash .ci/run
        env:
          CI: "true"

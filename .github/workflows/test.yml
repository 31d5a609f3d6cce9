# lsbench's own CI on GitHub Actions: what .ci/run does, as two jobs on Debian 12 (the packages
# come from Debian, as scripts/setup installs them). `test`: the README's test command, then
# the CI gate; `sanitize`: the suite under ASan+UBSan, then every fuzz target for 30 s.
# Checked against the workflow schema by tests/python/test_workflows.py.
name: test

on:
  push:
  pull_request:
  workflow_dispatch:

jobs:
  test:
    runs-on: ubuntu-latest
    container: debian:12
    timeout-minutes: 60
    steps:
      - name: Install what the checkout needs
        run: apt-get update -qq && apt-get install -y -qq git ca-certificates
      - uses: actions/checkout@v4
      - name: Set up and run the whole test suite (README)
        run: bash scripts/test
      - name: CI gate (every row exact against Embree, counters against results/ci-baseline.csv)
        run: python3 scripts/lsb gate

  sanitize:
    runs-on: ubuntu-latest
    container: debian:12
    timeout-minutes: 120
    steps:
      - name: Install what the checkout needs
        run: apt-get update -qq && apt-get install -y -qq git ca-certificates
      - uses: actions/checkout@v4
      - name: Set up
        run: bash scripts/setup
      - name: The suite under ASan and UBSan
        run: bash scripts/test-sanitize
      - name: Every fuzz target for 30 s
        run: bash scripts/fuzz 30
      - name: Keep what a crashing fuzz target left
        if: failure()
        uses: actions/upload-artifact@v4
        with:
          name: fuzz-artifacts
          path: build-fuzz/artifacts/
          if-no-files-found: ignore

# The CI plan (harness/plans/ci.csv) as a sharded benchmark: each matrix job sweeps one shard
# (`lsbench sweep --shard K/N`, every N-th row from the K-th), then one job joins the shards
# with scripts/lsb merge, gates the merged rows (scripts/lsb gate --results: every row exact
# against Embree, node visits and primitive tests per ray no worse than
# results/ci-baseline.csv) and uploads the CSV and the report. Throughput is kept, never gated:
# runners differ. Checked by tests/python/test_workflows.py (schema; shards 1..N all merged).
name: benchmark

on:
  pull_request:
  workflow_dispatch:
  schedule:
    - cron: "17 3 * * 1"

jobs:
  shard:
    runs-on: ubuntu-latest
    container: debian:12
    timeout-minutes: 60
    strategy:
      fail-fast: false
      matrix:
        shard: [1, 2, 3]
    steps:
      - name: Install what the checkout needs
        run: apt-get update -qq && apt-get install -y -qq git ca-certificates
      - uses: actions/checkout@v4
      - name: Set up (packages, Release build of lsbench)
        run: bash scripts/setup
      - name: Sweep shard ${{ matrix.shard }}/3 of the CI plan
        # Exit 1 (a row mismatches Embree) is for the gate to report once the shards are merged.
        run: |
          status=0
          build/harness/lsbench sweep --plan harness/plans/ci.csv --out shard --shard ${{ matrix.shard }}/3 \
            --threads 2 --repetitions 2 --min-time 0.1 --json shard/benchmarks.json || status=$?
          [ "$status" -eq 0 ] || [ "$status" -eq 1 ]
      - name: Hand the shard's Google Benchmark JSON to a tracker
        # github-action-benchmark's googlecpp tool reads name, real_time and time_unit per entry
        # (HARNESS.md, "Comparison CSV": sweep --json); kept as an artifact, never a gate.
        uses: benchmark-action/github-action-benchmark@v1
        with:
          name: lsbench CI plan, shard ${{ matrix.shard }}
          tool: googlecpp
          output-file-path: shard/benchmarks.json
          external-data-json-path: tracker/benchmarks-${{ matrix.shard }}.json
          fail-on-alert: false
      - uses: actions/upload-artifact@v4
        with:
          name: shard-${{ matrix.shard }}
          path: |
            shard/
            !shard/**/*.rays
          if-no-files-found: error

  gate:
    needs: shard
    runs-on: ubuntu-latest
    container: debian:12
    timeout-minutes: 20
    steps:
      - name: Install what the checkout and the scripts need
        run: apt-get update -qq && apt-get install -y -qq git ca-certificates python3 python3-matplotlib
      - uses: actions/checkout@v4
      - uses: actions/download-artifact@v4
        with:
          pattern: shard-*
          path: shards
      - name: Join the shards
        run: python3 scripts/lsb merge merged shards/shard-1 shards/shard-2 shards/shard-3
      - name: Gate the merged rows
        run: python3 scripts/lsb gate --results merged
      - name: Report
        if: always()
        run: python3 scripts/lsb report merged
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: ci-benchmark
          path: merged/

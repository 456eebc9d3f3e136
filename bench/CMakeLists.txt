# benchmarks (Google Benchmark); each prints figures that go into docs/

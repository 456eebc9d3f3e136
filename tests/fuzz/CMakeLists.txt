# libFuzzer targets and their corpora (see tests/fuzz/README.md)

# Driver benchmarks, one file per driver (added by their owners below).

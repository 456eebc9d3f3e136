# tests for core/io

# tests for core/bundle

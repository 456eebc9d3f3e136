# tools/: thin front ends (arguments, progress, output) over the libraries.

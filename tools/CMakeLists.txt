# Thin command-line drivers: argument parsing only, the work lives in the libraries.
add_subdirectory(polyc)
add_subdirectory(polyflare)

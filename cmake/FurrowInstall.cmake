# Installs the binary, plugins, public headers and the CMake package `furrow`.
# (Filled in with the SDK install rules.)

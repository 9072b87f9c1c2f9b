#include "furrow/runtime/cli.hpp"

int main(int argc, char** argv) { return furrow::runtime::run_cli(argc, argv); }

// lsbench: the program (harness/cli.h).
#include "harness/cli.h"

int main(int argc, char** argv) { return lsb::lsbench_main(argc, argv); }

// lsbench: placeholder main while the subcommands land.
#include <cstdio>
int main() { std::puts("lsbench"); return 0; }

// tinyobjloader's implementation, compiled from Debian's header into the fuzz build only, so
// that fuzz_obj gets coverage feedback and ASan/UBSan checks inside the OBJ parser (the shared
// library Debian ships is not instrumented). Same package, same code; the executable's copy
// takes precedence over the shared library's symbols.
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>

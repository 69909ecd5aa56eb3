# Turns glslangValidator's --vn header (a `const uint32_t NAME[] = {...};`)
# into a translation unit with external linkage plus a size symbol.
file(READ ${IN} body)
string(REGEX REPLACE "#pragma once" "" body "${body}")
string(REGEX REPLACE "const uint32_t ${SYM}\\[\\]" "extern const std::uint32_t ${SYM}[]; const std::uint32_t ${SYM}[]" body "${body}")
file(WRITE ${OUT} "// Generated from SPIR-V by OssaWrapSpv.cmake; do not edit.\n#include <cstddef>\n#include <cstdint>\nusing std::uint32_t;\n${body}\nextern const std::size_t ${SYM}_size; const std::size_t ${SYM}_size = sizeof(${SYM});\n")

// Exit 0 when the CPU runs x86-64-v3 code (AVX2, FMA, BMI2): the ISA lsbench's kernels use.
int main() {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2") ? 0 : 1;
}

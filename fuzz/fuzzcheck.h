#pragma once
// What a harness asserts beyond "no crash, no leak, no sanitizer report": a broken property
// prints what broke and aborts, which libFuzzer records as a crash and the replay test as a
// failure.
#include <cstdio>
#include <cstdlib>

#define FUZZ_CHECK(cond, what) \
    do { \
        if (!(cond)) { \
            std::fprintf(stderr, "fuzz property broken: %s (%s, %s:%d)\n", what, #cond, __FILE__, __LINE__); \
            std::abort(); \
        } \
    } while (0)

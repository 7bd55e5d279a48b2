/// \file python_launcher.cpp
/// \brief The Python interpreter as an executable of this build, for the TSan stage: a TSan
/// runtime cannot be preloaded into the system's `python3` (the interpreter crashes at start),
/// but linked into this launcher it serves the instrumented sfgmp module the interpreter
/// loads. `python_launcher -m pytest ...` behaves as `python3 -m pytest ...`.

#include <Python.h>

int main(int argc, char** argv) { return Py_BytesMain(argc, argv); }

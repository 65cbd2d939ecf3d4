// Negative control for tests/lib_hygiene.cmake (never compiled): every line but the
// placement new must be reported.
#include <iostream>
int* f() { return new int[3]; }
void g() { throw 1; }
void h(void* p) { ::new (p) int(1); }
#include <Eigen/Dense>
#include <vector>
std::vector<int> grows;

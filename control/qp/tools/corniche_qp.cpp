#include <cstdio>
int main() {
  std::puts("corniche-qp: not implemented yet");
  return 0;
}

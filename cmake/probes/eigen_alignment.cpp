// Prints Eigen's layout as this build's flags make it: "<heap alignment>;<static alignment>;
// <1 when its heap blocks come from plain malloc, else 0>".
#include <Eigen/Core>
#include <cstdio>

int main() {
  std::printf("%d;%d;%d", EIGEN_MAX_ALIGN_BYTES, EIGEN_MAX_STATIC_ALIGN_BYTES,
              EIGEN_MALLOC_ALREADY_ALIGNED ? 1 : 0);
  return 0;
}

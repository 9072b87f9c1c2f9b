// Prints Eigen's two alignments as this build's flags make them: "<heap>;<static>".
#include <Eigen/Core>
#include <cstdio>

int main() {
  std::printf("%d;%d", EIGEN_MAX_ALIGN_BYTES, EIGEN_MAX_STATIC_ALIGN_BYTES);
  return 0;
}

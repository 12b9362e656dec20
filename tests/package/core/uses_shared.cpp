#include <cstdio>

extern "C" int nearest_box(double ox, double oy, double dx, double dy);

int main() {
  const int from_left = nearest_box(0, 0.5, 1, 0);
  const int from_right = nearest_box(10, 0.5, -1, 0);
  std::printf("shared %d %d\n", from_left, from_right);
  return from_left == 0 && from_right == 1 ? 0 : 1;
}

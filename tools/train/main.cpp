// bcnav-train: offline training of the CNN on recorded runs, and scoring of frozen weights on
// recordings (`bcnav-train eval`). Everything is in the bcnav_train library (commands.hpp).
#include <cstdio>

#include "tools/train/commands.hpp"

int main(int argc, char** argv) {
  return bcnav::tools::train::train_main(argc, argv, stdout, stderr);
}

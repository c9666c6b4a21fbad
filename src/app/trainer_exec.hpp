#pragma once
// `isph train ARGS`: replaces this process by the trainer, `isph-train ARGS`, found next to the
// isph executable. The trainer alone links libtorch (app/train_main.cpp).

namespace isph {

// Does not return when the trainer starts; otherwise prints one message and returns 2.
// argv[0] is this program, argv[1] "train", the rest go to the trainer.
int exec_trainer(int argc, char** argv);

}  // namespace isph

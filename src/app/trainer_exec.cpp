#include "app/trainer_exec.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace isph {

int exec_trainer(int argc, char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) {
    fmt::print(stderr, "error: isph train: cannot locate the isph executable ({})\n", ec.message());
    return 2;
  }
  const std::string trainer = (self.parent_path() / "isph-train").string();
  std::vector<char*> args;
  args.push_back(const_cast<char*>(trainer.c_str()));
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(trainer.c_str(), args.data());
  fmt::print(stderr, "error: isph train: cannot start the trainer {}: {} (scripts/build.sh builds it beside isph)\n",
             trainer, std::strerror(errno));
  return 2;
}

}  // namespace isph

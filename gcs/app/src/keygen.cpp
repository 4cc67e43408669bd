#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "skytrack/protocol/signing.hpp"

namespace skytrack::gcs {

int keygen(const std::filesystem::path& out, bool force) {
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && !force) {
    std::cerr << "skytrack-gcs keygen: " << out.string() << " exists; use --force to replace it\n";
    return 1;
  }
  std::array<std::uint8_t, 32> bytes{};
  std::ifstream random{"/dev/urandom", std::ios::binary};
  if (!random.read(reinterpret_cast<char*>(bytes.data()), bytes.size())) {
    std::cerr << "skytrack-gcs keygen: cannot read /dev/urandom\n";
    return 1;
  }
  const protocol::SigningKey key{bytes};
  if (auto r = key.save(out); !r) {
    std::cerr << "skytrack-gcs keygen: " << out.string() << ": " << protocol::to_string(r.error()) << "\n";
    return 1;
  }
  std::cout << "wrote a 32-byte signing key to " << out.string()
            << " (mode 0600); give the same file to the payload (signing.key_file)\n";
  return 0;
}

}  // namespace skytrack::gcs

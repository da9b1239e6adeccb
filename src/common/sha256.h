#pragma once
// SHA-256 (OpenSSL libcrypto) as lower-case hexadecimal: the fixed hash of
// configs and robot model files (provenance.json, trajectory files). A
// library using it links OpenSSL::Crypto.
#include <stdexcept>
#include <string>

#include <openssl/evp.h>

namespace dircon {

/// Lower-case hexadecimal SHA-256 of `bytes` (64 characters).
inline std::string sha256Hex(const std::string& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &n, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("sha256Hex: OpenSSL EVP_Digest failed");
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < n; ++i) out += {hex[digest[i] >> 4], hex[digest[i] & 15]};
  return out;
}

}  // namespace dircon

#include "boomgov/runtime/signature.hpp"

#include "boomgov/runtime/files.hpp"

#include <sodium.h>

#include <fstream>
#include <sstream>

namespace boomgov {
namespace {

static_assert(crypto_sign_PUBLICKEYBYTES == sizeof(PublicKey) && crypto_sign_SECRETKEYBYTES == sizeof(SecretKey) &&
              crypto_sign_BYTES == sizeof(Signature));

constexpr const char* kPublicTag = "boomgov-ed25519-public";
constexpr const char* kSecretTag = "boomgov-ed25519-secret";

// sodium_init is idempotent and thread-safe; it picks the implementations and seeds the RNG.
bool sodium_ready() { return sodium_init() >= 0; }

bool read_key(const std::string& path, const char* tag, unsigned char* bytes, std::size_t size, std::string& error) {
  // A key file is one short line: the bounded, non-blocking reader refuses a FIFO, a device or
  // a large file at once.
  std::string head;
  if (!read_regular_file(path, "key file", 512, head, error)) return false;
  std::istringstream words(head);
  std::string word, hex, rest;
  words >> word >> hex >> rest;  // nothing may follow
  if (word != tag || !rest.empty() || !from_hex(hex, bytes, size)) {
    error = path + ": not a " + tag + " key file (expected one line '" + tag + " " + std::to_string(2 * size) + " hex digits')";
    return false;
  }
  return true;
}

}  // namespace

bool generate_key_pair(KeyPair& out, std::string& error) {
  if (!sodium_ready()) {
    error = "libsodium cannot start (sodium_init failed)";
    return false;
  }
  crypto_sign_keypair(out.public_key.data(), out.secret_key.data());
  return true;
}

Signature sign_message(std::string_view message, const SecretKey& key) {
  Signature signature{};
  if (!sodium_ready()) return signature;  // all zeros: verifies against no key
  crypto_sign_detached(signature.data(), nullptr, reinterpret_cast<const unsigned char*>(message.data()), message.size(), key.data());
  return signature;
}

bool verify_signature(std::string_view message, const Signature& signature, const PublicKey& key) {
  if (!sodium_ready()) return false;
  return crypto_sign_verify_detached(signature.data(), reinterpret_cast<const unsigned char*>(message.data()), message.size(),
                                     key.data()) == 0;
}

std::string to_hex(const unsigned char* bytes, std::size_t size) {
  static const char* digits = "0123456789abcdef";
  std::string out(2 * size, '0');
  for (std::size_t i = 0; i < size; ++i) {
    out[2 * i] = digits[bytes[i] >> 4];
    out[2 * i + 1] = digits[bytes[i] & 0xF];
  }
  return out;
}

bool from_hex(std::string_view hex, unsigned char* bytes, std::size_t size) {
  if (hex.size() != 2 * size) return false;
  auto nibble = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::size_t i = 0; i < size; ++i) {
    const int hi = nibble(hex[2 * i]), lo = nibble(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    bytes[i] = static_cast<unsigned char>(hi << 4 | lo);
  }
  return true;
}

std::string public_key_text(const PublicKey& key) { return std::string(kPublicTag) + " " + to_hex(key.data(), key.size()) + "\n"; }
std::string secret_key_text(const SecretKey& key) { return std::string(kSecretTag) + " " + to_hex(key.data(), key.size()) + "\n"; }

bool read_public_key(const std::string& path, PublicKey& out, std::string& error) {
  return read_key(path, kPublicTag, out.data(), out.size(), error);
}
bool read_secret_key(const std::string& path, SecretKey& out, std::string& error) {
  return read_key(path, kSecretTag, out.data(), out.size(), error);
}

}  // namespace boomgov

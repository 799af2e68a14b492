#pragma once
// ed25519 signatures of artifacts (docs/formats.md, "Signatures and trust"): keys and signatures
// as plain bytes and key files as one text line each. libsodium stays inside
// runtime/src/signature.cpp; nothing here includes it.

#include <array>
#include <string>
#include <string_view>

namespace boomgov {

using PublicKey = std::array<unsigned char, 32>;  // ed25519 public key
using SecretKey = std::array<unsigned char, 64>;  // libsodium's ed25519 secret key (seed + public key)
using Signature = std::array<unsigned char, 64>;

struct KeyPair {
  PublicKey public_key{};
  SecretKey secret_key{};
};

// A fresh key pair from the system's random source; false (with a message) only when libsodium
// cannot start.
bool generate_key_pair(KeyPair& out, std::string& error);
// Detached signature of `message`; verify_signature is true only for a signature that `key`'s
// secret made over exactly these bytes.
Signature sign_message(std::string_view message, const SecretKey& key);
bool verify_signature(std::string_view message, const Signature& signature, const PublicKey& key);

// Lower-case hex, and back (false on a wrong length or a non-hex character).
std::string to_hex(const unsigned char* bytes, std::size_t size);
bool from_hex(std::string_view hex, unsigned char* bytes, std::size_t size);

// Key files: one line "boomgov-ed25519-public HEX" / "boomgov-ed25519-secret HEX".
std::string public_key_text(const PublicKey& key);
std::string secret_key_text(const SecretKey& key);
// false with a one-line message naming the file and what is wrong.
bool read_public_key(const std::string& path, PublicKey& out, std::string& error);
bool read_secret_key(const std::string& path, SecretKey& out, std::string& error);

}  // namespace boomgov

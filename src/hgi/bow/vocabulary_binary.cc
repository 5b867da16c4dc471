// The binary vocabulary format (layout in vocabulary_io.h).

#include <cstring>
#include <stdexcept>

#include "hgi/bow/checksum.h"
#include "hgi/bow/file_bytes.h"
#include "hgi/bow/vocabulary_binary_header.h"
#include "hgi/bow/vocabulary_io.h"
#include "hgi/util/error.h"

namespace hgi::bow {

namespace {

bool IsLittleEndian() {
  const std::uint32_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

template <class T>
void Append(std::string& out, const T* data, std::size_t count) {
  out.append(reinterpret_cast<const char*>(data), count * sizeof(T));
}

template <class T>
void Put(std::string& out, std::size_t offset, T value) {
  std::memcpy(out.data() + offset, &value, sizeof(T));
}

}  // namespace

std::string BinaryHeader::Encode() const {
  std::string out(kBinaryHeaderBytes, '\0');
  std::memcpy(out.data(), kBinaryMagic, sizeof(kBinaryMagic));
  Put(out, 8, version);
  Put(out, 12, static_cast<std::uint32_t>(type));
  Put(out, 16, descriptor_bytes);
  Put(out, 20, branching);
  Put(out, 24, depth);
  Put(out, 28, weighting);
  Put(out, 32, scoring);
  Put(out, 36, description_bytes);
  Put(out, 40, nodes);
  Put(out, 48, words);
  return out;
}

BinaryHeader BinaryHeader::Decode(const std::string& bytes, std::uint64_t file_size,
                                  const std::string& path) {
  if (bytes.size() < kBinaryHeaderBytes || file_size < kBinaryHeaderBytes + sizeof(std::uint64_t))
    throw InputError(path, "truncated: " + std::to_string(file_size) +
                               " bytes, shorter than a vocabulary header");
  if (std::memcmp(bytes.data(), kBinaryMagic, sizeof(kBinaryMagic)) != 0)
    throw InputError(path, "not an hgi-slam binary vocabulary (bad magic)");
  const auto get32 = [&](std::size_t offset) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + offset, sizeof(v));
    return v;
  };
  const auto get64 = [&](std::size_t offset) {
    std::uint64_t v;
    std::memcpy(&v, bytes.data() + offset, sizeof(v));
    return v;
  };
  BinaryHeader h;
  h.version = get32(8);
  if (h.version == 0) throw InputError(path, "corrupt: format version 0");
  if (h.version > kBinaryVersion)
    throw InputError(path, "format version " + std::to_string(h.version) +
                               " is newer than this build reads (" +
                               std::to_string(kBinaryVersion) + "); update hgi-slam");
  const std::uint32_t type = get32(12);
  if (type < 1 || type > static_cast<std::uint32_t>(DescriptorType::kFloat128))
    throw InputError(path, "corrupt: unknown descriptor type code " + std::to_string(type));
  h.type = static_cast<DescriptorType>(type);
  h.descriptor_bytes = get32(16);
  h.branching = get32(20);
  h.depth = get32(24);
  h.weighting = get32(28);
  h.scoring = get32(32);
  h.description_bytes = get32(36);
  h.nodes = get64(40);
  h.words = get64(48);
  if (get64(56) != 0) throw InputError(path, "corrupt: reserved header field is not zero");
  if (h.descriptor_bytes != DescriptorBytes(h.type))
    throw InputError(path, "corrupt: " + std::to_string(h.descriptor_bytes) + " bytes per " +
                               ToString(h.type) + " descriptor (expected " +
                               std::to_string(DescriptorBytes(h.type)) + ")");
  if (h.weighting > static_cast<std::uint32_t>(Weighting::kBinary))
    throw InputError(path, "corrupt: unknown weighting code " + std::to_string(h.weighting));
  if (h.scoring != static_cast<std::uint32_t>(Scoring::kL1) &&
      h.scoring != static_cast<std::uint32_t>(Scoring::kL2) &&
      h.scoring != static_cast<std::uint32_t>(Scoring::kCosine))
    throw InputError(path, "corrupt: unknown scoring code " + std::to_string(h.scoring));
  if (h.description_bytes > kMaxDescriptionBytes)
    throw InputError(path, "corrupt: description too long");
  if (h.nodes == 0 || h.nodes >= kNoNode || h.words >= h.nodes)
    throw InputError(path, "corrupt: " + std::to_string(h.nodes) + " nodes and " +
                               std::to_string(h.words) + " words");
  return h;
}

std::uint64_t BinaryHeader::fileBytes() const {
  return kBinaryHeaderBytes + description_bytes + nodes * (sizeof(NodeId) + descriptor_bytes) +
         words * sizeof(double) + sizeof(std::uint64_t);
}

template <class Traits>
void SaveBinaryVocabulary(const Vocabulary<Traits>& v, const std::string& path) {
  if (!IsLittleEndian())
    throw std::runtime_error("binary vocabularies are little-endian; this host is not");
  BinaryHeader h;
  h.type = Traits::kType;
  h.descriptor_bytes = static_cast<std::uint32_t>(DescriptorBytes(Traits::kType));
  h.branching = static_cast<std::uint32_t>(v.branching());
  h.depth = static_cast<std::uint32_t>(v.depth());
  h.weighting = static_cast<std::uint32_t>(v.weighting());
  h.scoring = static_cast<std::uint32_t>(v.scoring());
  const std::string description = v.description().substr(0, kMaxDescriptionBytes);
  h.description_bytes = static_cast<std::uint32_t>(description.size());
  h.nodes = v.numNodes();
  h.words = v.numWords();

  std::string out = h.Encode();
  out.reserve(h.fileBytes());
  out += description;
  Append(out, v.parents().data(), v.parents().size());
  Append(out, v.descriptors().data(), v.descriptors().size());
  Append(out, v.wordWeights().data(), v.wordWeights().size());
  const std::uint64_t checksum = Checksum64(out.data(), out.size());
  Append(out, &checksum, 1);
  WriteFileBytes(path, out);
}

template <class Traits>
Vocabulary<Traits> LoadBinaryVocabulary(const std::string& path) {
  using Value = typename Traits::Value;
  if (!IsLittleEndian())
    throw InputError(path, "binary vocabularies are little-endian; this host is not");
  // Straight from the file into the final arrays, checksummed on the way: one pass, no copy.
  FileReader in(path);
  std::string head(kBinaryHeaderBytes, '\0');
  if (in.size() >= kBinaryHeaderBytes) in.read(head.data(), head.size());
  const BinaryHeader h = BinaryHeader::Decode(head, in.size(), path);
  const std::uint64_t expected = h.fileBytes();
  if (in.size() < expected)
    throw InputError(path, "truncated: " + std::to_string(in.size()) + " bytes, expected " +
                               std::to_string(expected));
  if (in.size() > expected)
    throw InputError(path,
                     "corrupt: " + std::to_string(in.size() - expected) + " bytes after the end");

  ChecksumStream checksum;
  checksum.update(head.data(), head.size());
  const auto read = [&](void* out, std::size_t bytes) {
    in.read(out, bytes);
    checksum.update(out, bytes);
  };
  const std::size_t n = static_cast<std::size_t>(h.nodes);
  std::string description(h.description_bytes, '\0');
  read(description.data(), description.size());
  std::vector<NodeId> parents(n);
  read(parents.data(), n * sizeof(NodeId));
  std::vector<Value> descriptors(n * Traits::kLength);
  read(descriptors.data(), descriptors.size() * sizeof(Value));
  std::vector<double> weights(static_cast<std::size_t>(h.words));
  read(weights.data(), weights.size() * sizeof(double));
  std::uint64_t stored = 0;
  in.read(&stored, sizeof(stored));
  if (checksum.finish() != stored) throw InputError(path, "corrupt: checksum mismatch");
  if (h.type != Traits::kType)
    throw InputError(path, "holds a " + ToString(h.type) + " vocabulary, not the " +
                               ToString(Traits::kType) + " vocabulary expected");

  VocabularyParams params;
  params.branching = static_cast<int>(h.branching);
  params.depth = static_cast<int>(h.depth);
  params.weighting = static_cast<Weighting>(h.weighting);
  params.scoring = static_cast<Scoring>(h.scoring);
  try {
    Vocabulary<Traits> v(params, std::move(parents), std::move(descriptors), std::move(weights));
    v.setDescription(std::move(description));
    return v;
  } catch (const std::invalid_argument& e) {
    throw InputError(path, std::string("corrupt tree: ") + e.what());
  }
}

#define HGI_BOW_INSTANTIATE_BINARY(Traits)                                           \
  template void SaveBinaryVocabulary(const Vocabulary<Traits>&, const std::string&); \
  template Vocabulary<Traits> LoadBinaryVocabulary<Traits>(const std::string&);
HGI_BOW_INSTANTIATE_BINARY(BinaryDescriptor256)
HGI_BOW_INSTANTIATE_BINARY(FloatDescriptor256)
HGI_BOW_INSTANTIATE_BINARY(ByteDescriptor128)
HGI_BOW_INSTANTIATE_BINARY(FloatDescriptor128)
#undef HGI_BOW_INSTANTIATE_BINARY

}  // namespace hgi::bow

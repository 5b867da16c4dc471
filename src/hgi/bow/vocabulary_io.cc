#include "hgi/bow/vocabulary_io.h"

#include <cstring>
#include <fstream>

#include "hgi/bow/vocabulary_binary_header.h"
#include "hgi/bow/vocabulary_text_lines.h"
#include "hgi/util/error.h"

namespace hgi::bow {

std::string ToString(VocabularyFormat format) {
  return format == VocabularyFormat::kBinary ? "binary" : "dbow2-text";
}

VocabularyFormat FormatForPath(const std::string& path) {
  const std::string suffix = ".txt";
  const bool text = path.size() >= suffix.size() &&
                    path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  return text ? VocabularyFormat::kDbow2Text : VocabularyFormat::kBinary;
}

namespace {

// Whether the descriptor values of a node line (after parent and leaf flag, before the
// weight) hold anything but digits.
bool DescriptorValuesLookFloat(const std::string& line) {
  std::size_t token = 0;
  bool in_token = false;
  const std::size_t last = line.find_last_not_of(" \t\r");
  const std::size_t weight_start = line.find_last_of(" \t", last);
  for (std::size_t i = 0; i < weight_start && i < line.size(); ++i) {
    const char c = line[i];
    const bool space = c == ' ' || c == '\t';
    if (!space && !in_token) ++token;
    in_token = !space;
    if (!space && token > 2 && (c < '0' || c > '9')) return true;
  }
  return false;
}

}  // namespace

VocabularyFileKind PeekVocabularyFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open vocabulary file");
  in.seekg(0, std::ios::end);
  const auto file_size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  std::string head(kBinaryHeaderBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.size() >= sizeof(kBinaryMagic) &&
      std::memcmp(head.data(), kBinaryMagic, sizeof(kBinaryMagic)) == 0)
    return {VocabularyFormat::kBinary, BinaryHeader::Decode(head, file_size, path).type};

  // DBoW2 text: "k L scoring weighting", then a node line whose length gives the type.
  in.clear();
  in.seekg(0);
  std::string first, second;
  std::getline(in, first);
  TextCursor header(first.data(), first.data() + first.size());
  int numbers[4];
  for (int& n : numbers)
    if (!header.parse(&n))
      throw InputError(path, "not a vocabulary (neither hgi-slam binary nor DBoW2 text)");
  if (!header.atEnd())
    throw InputError(path, "not a vocabulary (neither hgi-slam binary nor DBoW2 text)");
  while (std::getline(in, second) &&
         TextCursor(second.data(), second.data() + second.size()).atEnd()) {
  }
  const std::size_t values = TextCursor(second.data(), second.data() + second.size()).countTokens();
  if (values == 0) throw InputError(path, "truncated: no nodes after the header line");
  // 128 values are salient bytes or SIFT floats: floats are the ones with a non-digit.
  const bool floats = DescriptorValuesLookFloat(second);
  for (DescriptorType t : kDescriptorTypes)
    if (values == std::size_t(DescriptorLength(t)) + 3 &&
        (values != 131 || floats == IsFloatDescriptor(t)))
      return {VocabularyFormat::kDbow2Text, t};
  throw InputError(path,
                   "line 2: " + std::to_string(values) +
                       " numbers, which fits no known descriptor (orb 35, salient and sift 131, "
                       "superpoint 259)");
}

template <class Traits>
void SaveVocabulary(const Vocabulary<Traits>& vocabulary, const std::string& path,
                    VocabularyFormat format) {
  if (format == VocabularyFormat::kBinary)
    SaveBinaryVocabulary(vocabulary, path);
  else
    ExportDbow2Text(vocabulary, path);
}

template <class Traits>
Vocabulary<Traits> LoadVocabulary(const std::string& path) {
  const VocabularyFileKind kind = PeekVocabularyFile(path);
  if (kind.type != Traits::kType)
    throw InputError(path, "holds a " + ToString(kind.type) + " vocabulary, not the " +
                               ToString(Traits::kType) + " vocabulary expected");
  if (kind.format == VocabularyFormat::kBinary) return LoadBinaryVocabulary<Traits>(path);
  Vocabulary<Traits> v = ImportDbow2Text<Traits>(path);
  v.setDescription("imported from DBoW2 text " + path);
  return v;
}

AnyVocabulary LoadAnyVocabulary(const std::string& path) {
  switch (PeekVocabularyFile(path).type) {
    case DescriptorType::kBinary256:
      return LoadVocabulary<BinaryDescriptor256>(path);
    case DescriptorType::kFloat256:
      return LoadVocabulary<FloatDescriptor256>(path);
    case DescriptorType::kUint8x128:
      return LoadVocabulary<ByteDescriptor128>(path);
    case DescriptorType::kFloat128:
      return LoadVocabulary<FloatDescriptor128>(path);
  }
  throw InputError(path, "unknown descriptor type");
}

void SaveAnyVocabulary(const AnyVocabulary& vocabulary, const std::string& path,
                       VocabularyFormat format) {
  std::visit([&](const auto& v) { SaveVocabulary(v, path, format); }, vocabulary);
}

DescriptorType TypeOf(const AnyVocabulary& vocabulary) {
  return std::visit(
      [](const auto& v) { return std::decay_t<decltype(v)>::DescriptorTraits::kType; }, vocabulary);
}

#define HGI_BOW_INSTANTIATE_IO(T)                                                           \
  template void SaveVocabulary(const Vocabulary<T>&, const std::string&, VocabularyFormat); \
  template Vocabulary<T> LoadVocabulary<T>(const std::string&);
HGI_BOW_INSTANTIATE_IO(BinaryDescriptor256)
HGI_BOW_INSTANTIATE_IO(FloatDescriptor256)
HGI_BOW_INSTANTIATE_IO(ByteDescriptor128)
HGI_BOW_INSTANTIATE_IO(FloatDescriptor128)
#undef HGI_BOW_INSTANTIATE_IO

}  // namespace hgi::bow

// The DBoW2 text vocabulary format of ORB-SLAM2's ORBvoc.txt (layout in vocabulary_io.h).
// Numbers are parsed with std::from_chars and written with std::to_chars in their shortest
// exact form, so export -> import reproduces every weight bit for bit.

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "hgi/bow/file_bytes.h"
#include "hgi/bow/vocabulary_io.h"
#include "hgi/bow/vocabulary_text_lines.h"
#include "hgi/util/error.h"

namespace hgi::bow {

namespace {

// DBoW2's ScoringType codes beyond the two we support, for a clear refusal.
const char* Dbow2ScoringName(int code) {
  switch (code) {
    case 2:
      return "chi-square";
    case 3:
      return "KL divergence";
    case 4:
      return "Bhattacharyya";
    case 5:
      return "dot product";
    default:
      return "unknown";
  }
}

bool ParseValue(TextCursor& c, std::uint8_t* out) {
  int v = 0;
  if (!c.parse(&v) || v < 0 || v > 255) return false;
  *out = static_cast<std::uint8_t>(v);
  return true;
}
bool ParseValue(TextCursor& c, float* out) { return c.parse(out) && std::isfinite(*out); }

void AppendNumber(std::string& out, std::uint8_t v) {
  char buf[4];
  const auto r = std::to_chars(buf, buf + sizeof(buf), static_cast<int>(v));
  out.append(buf, r.ptr);
}
template <class T>
void AppendNumber(std::string& out, T v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, r.ptr);
}

}  // namespace

template <class Traits>
Vocabulary<Traits> ImportDbow2Text(const std::string& path) {
  using Value = typename Traits::Value;
  constexpr int kLength = Traits::kLength;
  const std::string text = ReadFileBytes(path);
  TextLines lines(text);
  const auto fail = [&](const std::string& problem) { return InputError(path, problem); };
  const auto fail_at = [&](const std::string& problem) {
    return InputError(path, "line " + std::to_string(lines.number()) + ": " + problem);
  };

  TextCursor header;
  if (!lines.next(&header)) throw fail("empty file, not a DBoW2 text vocabulary");
  int k = 0, depth = 0, scoring = 0, weighting = 0;
  if (!header.parse(&k) || !header.parse(&depth) || !header.parse(&scoring) ||
      !header.parse(&weighting) || !header.atEnd())
    throw fail("not a DBoW2 text vocabulary (the first line must be \"k L scoring weighting\")");
  if (k < 1 || depth < 1) throw fail("not a DBoW2 text vocabulary (k and L must be positive)");
  if (scoring >= 2 && scoring <= 5)
    throw fail("DBoW2 scoring " + std::to_string(scoring) + " (" + Dbow2ScoringName(scoring) +
               ") is not supported (0 L1, 1 L2)");
  if (scoring < 0 || scoring > 5 || weighting < 0 || weighting > 3)
    throw fail("not a DBoW2 text vocabulary (scoring must be 0-5 and weighting 0-3)");

  VocabularyParams params;
  params.branching = k;
  params.depth = depth;
  params.scoring = static_cast<Scoring>(scoring);
  params.weighting = static_cast<Weighting>(weighting);

  std::vector<NodeId> parents{kNoNode};
  std::vector<Value> descriptors(kLength, Value{0});
  std::vector<std::uint8_t> marked_leaf{0};
  std::vector<std::uint8_t> has_children{0};
  std::vector<double> weights;
  TextCursor line;
  while (lines.next(&line)) {
    if (line.atEnd()) continue;  // blank lines (DBoW2 files end with one)
    const std::size_t id = parents.size();
    const std::size_t tokens = line.countTokens();
    if (tokens != std::size_t(kLength) + 3)
      throw fail_at("expected " + std::to_string(kLength + 3) + " numbers (parent, leaf flag, " +
                    std::to_string(kLength) + " " + ToString(Traits::kType) +
                    " descriptor values, weight), found " + std::to_string(tokens));
    long long parent = -1;
    int leaf = -1;
    if (!line.parse(&parent) || parent < 0 || static_cast<std::size_t>(parent) >= id)
      throw fail_at("parent id does not name an earlier node");
    if (!line.parse(&leaf) || (leaf != 0 && leaf != 1)) throw fail_at("leaf flag must be 0 or 1");
    if (marked_leaf[static_cast<std::size_t>(parent)])
      throw fail_at("parent " + std::to_string(parent) + " is marked as a leaf");
    descriptors.resize(descriptors.size() + kLength);
    Value* d = descriptors.data() + id * kLength;
    for (int i = 0; i < kLength; ++i)
      if (!ParseValue(line, d + i))
        throw fail_at("descriptor value " + std::to_string(i + 1) + " is not valid");
    double weight = 0;
    if (!line.parse(&weight) || !std::isfinite(weight) || weight < 0)
      throw fail_at("weight is not a number >= 0");
    parents.push_back(static_cast<NodeId>(parent));
    has_children[static_cast<std::size_t>(parent)] = 1;
    marked_leaf.push_back(static_cast<std::uint8_t>(leaf));
    has_children.push_back(0);
    if (leaf) weights.push_back(weight);  // internal weights are always 0 in DBoW2 and unused
  }
  if (parents.size() == 1) throw fail("truncated: no nodes after the header line");
  for (std::size_t i = 1; i < parents.size(); ++i)
    if (!marked_leaf[i] && !has_children[i])
      throw fail("truncated or corrupt: node " + std::to_string(i) +
                 " is not a leaf but has no children");
  try {
    return Vocabulary<Traits>(params, std::move(parents), std::move(descriptors),
                              std::move(weights));
  } catch (const std::invalid_argument& e) {
    throw fail(std::string("corrupt tree: ") + e.what());
  }
}

template <class Traits>
void ExportDbow2Text(const Vocabulary<Traits>& v, const std::string& path) {
  if (v.scoring() == Scoring::kCosine)
    throw InputError(path, "DBoW2 text has no cosine scoring; use l1 or l2, or the binary format");
  std::string out;
  out.reserve(v.numNodes() * (std::size_t(Traits::kLength) * 4 + 32));
  // The header as ORB-SLAM2 writes it, with its double space before the scoring code.
  out += std::to_string(v.branching()) + " " + std::to_string(v.depth()) + "  " +
         std::to_string(static_cast<int>(v.scoring())) + " " +
         std::to_string(static_cast<int>(v.weighting())) + "\n";
  for (NodeId n = 1; n < v.numNodes(); ++n) {
    AppendNumber(out, v.parent(n));
    const bool leaf = v.isLeaf(n);
    out += leaf ? " 1 " : " 0 ";
    const auto* d = v.descriptor(n);
    for (int i = 0; i < Traits::kLength; ++i) {
      AppendNumber(out, d[i]);
      out += ' ';
    }
    out += ' ';
    if (leaf)
      AppendNumber(out, v.wordWeight(v.wordOfNode(n)));
    else
      out += '0';
    out += '\n';
  }
  WriteFileBytes(path, out);
}

#define HGI_BOW_INSTANTIATE_TEXT(Traits)                                        \
  template void ExportDbow2Text(const Vocabulary<Traits>&, const std::string&); \
  template Vocabulary<Traits> ImportDbow2Text<Traits>(const std::string&);
HGI_BOW_INSTANTIATE_TEXT(BinaryDescriptor256)
HGI_BOW_INSTANTIATE_TEXT(FloatDescriptor256)
HGI_BOW_INSTANTIATE_TEXT(ByteDescriptor128)
HGI_BOW_INSTANTIATE_TEXT(FloatDescriptor128)
#undef HGI_BOW_INSTANTIATE_TEXT

}  // namespace hgi::bow

#pragma once
// Vocabulary files.
//
// Binary (ours, little-endian; loads a 1M-word vocabulary in tens of milliseconds):
//   offset  0  char[8] magic "HGIVOCAB"
//           8  u32 format version (1)
//          12  u32 descriptor type (1 orb, 2 superpoint, 3 salient, 4 sift)
//          16  u32 bytes per descriptor (32, 1024, 128, 512)
//          20  u32 branching k          24  u32 depth L
//          28  u32 weighting (0 tf-idf, 1 tf, 2 idf, 3 binary)
//          32  u32 scoring (0 l1, 1 l2, 100 cosine)
//          36  u32 description length D (UTF-8 text, at most 64 KiB)
//          40  u64 node count N         48  u64 word count W
//          56  u64 reserved, 0
//          64  D bytes of description
//              N x u32 parent ids (root: 0xFFFFFFFF)
//              N descriptors (the root's are zero)
//              W x f64 word weights, in word order
//              u64 checksum (Checksum64) of every byte before it
//
// DBoW2 text (ORB-SLAM2's ORBvoc.txt, TemplatedVocabulary::saveToTextFile): a first line
// "k L scoring weighting", then one line per node except the root, in node order:
// "parent_id is_leaf v_1 ... v_D weight" (orb descriptors as 32 byte values 0-255). Leaves are
// numbered as words in line order. The same layout with 128 byte values, 256 floats or 128
// floats holds salient, superpoint and sift vocabularies (floats are told from bytes by their
// decimal points). Import accepts DBoW2 scoring codes 0 (L1) and 1 (L2).
//
// Every load error is an InputError naming the file and the problem (truncated, corrupt,
// wrong descriptor type, newer version, malformed line N).

#include <string>
#include <variant>

#include "hgi/bow/vocabulary.h"

namespace hgi::bow {

enum class VocabularyFormat { kBinary, kDbow2Text };
std::string ToString(VocabularyFormat format);  // binary, dbow2-text

/// DBoW2 text for names ending in ".txt", binary otherwise.
VocabularyFormat FormatForPath(const std::string& path);

/// The file's format (sniffed from its first bytes) and descriptor type (from the binary header
/// or from the number of values on the first text node line), without loading it.
struct VocabularyFileKind {
  VocabularyFormat format;
  DescriptorType type;
};
VocabularyFileKind PeekVocabularyFile(const std::string& path);

template <class Traits>
void SaveVocabulary(const Vocabulary<Traits>& vocabulary, const std::string& path,
                    VocabularyFormat format);
/// Loads either format (sniffed). Throws InputError, also when the file holds another type.
template <class Traits>
Vocabulary<Traits> LoadVocabulary(const std::string& path);

/// The two formats one at a time (LoadVocabulary dispatches to these).
template <class Traits>
void SaveBinaryVocabulary(const Vocabulary<Traits>& vocabulary, const std::string& path);
template <class Traits>
Vocabulary<Traits> LoadBinaryVocabulary(const std::string& path);
template <class Traits>
void ExportDbow2Text(const Vocabulary<Traits>& vocabulary, const std::string& path);
template <class Traits>
Vocabulary<Traits> ImportDbow2Text(const std::string& path);

/// A vocabulary of any descriptor type, for tools that learn the type from the file.
using AnyVocabulary =
    std::variant<OrbVocabulary, SuperPointVocabulary, SalientVocabulary, SiftVocabulary>;
AnyVocabulary LoadAnyVocabulary(const std::string& path);
void SaveAnyVocabulary(const AnyVocabulary& vocabulary, const std::string& path,
                       VocabularyFormat format);
DescriptorType TypeOf(const AnyVocabulary& vocabulary);

}  // namespace hgi::bow

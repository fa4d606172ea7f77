// SPDX-License-Identifier: GPL-3.0-or-later
// The genomes of a run database as stored (run_store_impl.hpp): each genome's JSON text compressed by zlib
// (schema version 2), against its first parent's genome while that chain is short, else alone (a keyframe);
// read back down its chain to a keyframe or a cached text, with an Error naming the robot if any genome on
// the way is damaged. Schema version 1 stores the text as it is.
#include <zlib.h>

#include <algorithm>

#include "run_store_impl.hpp"

namespace recolab::evolution {
namespace detail {

// A genome as zlib compresses it (RFC 1950, level 9, 32 KB window; the output depends only on the input,
// the dictionary and the zlib version), with `dictionary` as zlib's preset dictionary unless it is null
// (zlib uses the dictionary's last 32 KB).
std::string deflateGenome(const std::string& text, const std::string* dictionary) {
  z_stream z{};
  if (deflateInit2(&z, 9, Z_DEFLATED, 15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw Error("run database: zlib cannot compress a genome (out of memory?)");
  std::string out;
  int rc = Z_OK;
  if (dictionary)
    rc = deflateSetDictionary(&z, reinterpret_cast<const Bytef*>(dictionary->data()),
                              static_cast<uInt>(dictionary->size()));
  if (rc == Z_OK) {
    out.resize(deflateBound(&z, static_cast<uLong>(text.size())));
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
    z.avail_in = static_cast<uInt>(text.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    rc = deflate(&z, Z_FINISH);
    out.resize(z.total_out);
  }
  deflateEnd(&z);
  if (rc != Z_STREAM_END)
    throw Error("run database: zlib failed to compress a genome (" + std::to_string(rc) + ")");
  return out;
}

// The text of a genome stored by deflateGenome; `dictionary` is what it was compressed against (null for a
// keyframe). A stream that is cut, altered, followed by other bytes, or needs another dictionary than the
// one given is an Error saying which.
std::string inflateGenome(const std::string& blob, const std::string* dictionary) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) throw Error("zlib cannot decompress (out of memory?)");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(blob.data()));
  z.avail_in = static_cast<uInt>(blob.size());
  std::string out;
  std::string why;
  bool usedDictionary = false;
  for (;;) {
    if (out.size() - z.total_out < 4096) {
      if (out.size() >= kMaxGenomeBytes) {
        why = "it decompresses to more than " + std::to_string(kMaxGenomeBytes >> 20) + " MB";
        break;
      }
      out.resize(std::max<std::size_t>(2 * out.size(), 4 * blob.size() + 4096));
    }
    z.next_out = reinterpret_cast<Bytef*>(out.data() + z.total_out);
    z.avail_out = static_cast<uInt>(out.size() - z.total_out);
    const int rc = inflate(&z, Z_NO_FLUSH);
    if (rc == Z_NEED_DICT) {
      if (!dictionary) {
        why = "it was compressed against another genome, but its row names none";
        break;
      }
      if (inflateSetDictionary(&z, reinterpret_cast<const Bytef*>(dictionary->data()),
                               static_cast<uInt>(dictionary->size())) != Z_OK) {
        why = "it was compressed against another genome than its base robot's";
        break;
      }
      usedDictionary = true;
      continue;
    }
    if (rc == Z_STREAM_END) {
      if (z.avail_in != 0)
        why = std::to_string(z.avail_in) + " bytes follow its compressed data";
      else if (dictionary && !usedDictionary)
        why = "its row names a base robot, but it was compressed alone";
      break;
    }
    if (rc == Z_OK) continue;
    if (rc == Z_BUF_ERROR && z.avail_in == 0) {
      why = "its compressed data is cut short";
      break;
    }
    why =
        "it does not decompress (zlib: " + (z.msg ? std::string(z.msg) : "error " + std::to_string(rc)) + ")";
    break;
  }
  const std::size_t produced = z.total_out;
  inflateEnd(&z);
  if (!why.empty()) throw Error(why);
  out.resize(produced);
  return out;
}

}  // namespace detail

using namespace detail;

/// The genome of a row selected as (..., id at c0, genome at c0 + 1, ..., genome_base, genome_depth at
/// baseColumn and baseColumn + 1).
RunStore::Impl::StoredGenome RunStore::Impl::storedGenome(const Statement& s, int c0, int baseColumn) {
  StoredGenome g;
  g.id = static_cast<std::uint64_t>(s.integer(c0));
  g.type = s.type(c0 + 1);
  g.bytes = g.type == SQLITE_TEXT ? s.text(c0 + 1) : s.blob(c0 + 1);
  if (!s.isNull(baseColumn)) g.base = static_cast<std::uint64_t>(s.integer(baseColumn));
  g.depth = static_cast<int>(s.integer(baseColumn + 1));
  return g;
}

std::optional<RunStore::Impl::StoredGenome> RunStore::Impl::loadGenome(std::uint64_t id) const {
  Statement s(db, "SELECT r.id, r.genome" + genomeColumns() + " FROM robots r WHERE r.id = ?", file);
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return storedGenome(s, 0, 2);
}

/// The genome JSON text of a stored robot exactly as it was written: a text row as it is, a compressed
/// one decompressed against its base robot's text (decoded the same way, down to a keyframe or a cached
/// text). An Error naming the robot if it, or a genome it is stored against, is damaged.
std::string RunStore::Impl::genomeText(const StoredGenome& g) const {
  const std::lock_guard<std::mutex> lock(genomeMutex);
  if (const auto* e = genomeCache.find(g.id)) return e->text;
  const std::string name = file.string() + ": robot " + std::to_string(g.id);
  std::vector<StoredGenome> chain{g};  // the robot, then its bases down to a cached or self-contained one
  std::optional<std::string> dictionary;
  while (chain.back().type == SQLITE_BLOB && chain.back().base) {
    const std::uint64_t base = *chain.back().base;
    const std::string of =
        chain.size() == 1 ? std::string() : " (robot " + std::to_string(chain.back().id) + ")";
    if (base >= chain.back().id)
      throw Error(name + ": its stored genome is damaged (the genome it is stored against" + of +
                  " is robot " + std::to_string(base) + ", not an earlier robot)");
    if (const auto* e = genomeCache.find(base)) {
      dictionary = e->text;
      break;
    }
    auto next = loadGenome(base);
    if (!next)
      throw Error(name + ": its stored genome is damaged (it is stored against robot " +
                  std::to_string(base) + of + ", which is not in the database)");
    chain.push_back(std::move(*next));
  }
  std::string text;
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    try {
      if (it->type == SQLITE_TEXT)
        text = it->bytes;
      else if (it->type == SQLITE_BLOB)
        text = inflateGenome(it->bytes, it->base ? &*dictionary : nullptr);
      else
        throw Error("it is neither JSON text nor compressed data");
    } catch (const Error& e) {
      const std::string why = printable(e.what());
      throw Error(name + ": its stored genome is damaged (" +
                  (it->id == g.id
                       ? why
                       : "robot " + std::to_string(it->id) + ", whose genome it is stored against: " + why) +
                  ")");
    }
    genomeCache.put(it->id, text, it->depth);
    dictionary = text;
  }
  return text;
}

/// A stored robot's genome text and depth (from `batch`, the robots of the commit under way, first), or
/// nothing if it is not stored.
std::optional<GenomeCache::Entry> RunStore::Impl::genomeEntry(
    std::uint64_t id, const std::map<std::uint64_t, GenomeCache::Entry>& batch) const {
  if (const auto it = batch.find(id); it != batch.end()) return it->second;
  {
    const std::lock_guard<std::mutex> lock(genomeMutex);
    if (const auto* e = genomeCache.find(id)) return *e;
  }
  const auto g = loadGenome(id);
  if (!g) return std::nullopt;
  return GenomeCache::Entry{genomeText(*g), g->depth};
}

}  // namespace recolab::evolution

// The CPU form of a kernel: a loop over rays in <W x T> steps around the shared body, reading and
// writing structure-of-arrays buffers, with the last partial vector staged through the stack.
#pragma once
#include "compiler/codegen/kernel_body.h"

#include <llvm/IR/Module.h>

#include <span>
#include <string>
#include <vector>

namespace polyc::codegen {

// void <kernel_symbol>(ptr inputs, ptr outputs, i64 count, ptr table): the polyc_kernel_fn of
// the ABI. With more than one chunk the body calls the chunk functions (declared here, defined
// wherever emit_chunk_function put them).
llvm::Function* emit_cpu_kernel(llvm::Module& m, const TargetDescription& t, const KernelSpec& k,
                                const KernelBody& body, const std::vector<NodeRange>& chunks,
                                std::span<const double> folded_table, bool small_calls = false);

// Entries of a kernel's coefficient table: the normalization header, then one per pattern term.
std::size_t table_entries(const KernelSpec& k);
// Whether the CPU kernel broadcasts its table into vectors once per call (targets without
// broadcast memory operands, tables small enough to stay in L1, one function).
bool expands_table(const TargetDescription& t, const KernelSpec& k, std::size_t num_chunks);

// Whether a chunked kernel runs tiled (targets without broadcast memory operands): each chunk
// over a tile of ray vectors with its coefficients broadcast once per tile, the next chunk's
// broadcast spread over the current chunk's loop (two coefficient buffers).
bool tiles_chunks(const TargetDescription& t, const KernelSpec& k, std::size_t num_chunks);
// Ray vectors per tile: their u and slots (~30 KiB of float) next to two chunks' coefficient
// buffers (<= 16 KiB each). Zen 3, the same path compiled both ways and timed interleaved in one
// process: 64 vectors 3-10 % faster than 32 at image degrees 5 and 7; 128 vectors as fast as 64
// at 4096 rays per call (1.5-4 % faster at 1024, where they make one tile per call).
constexpr unsigned kTileVectors = 64;
// Operations per chunk function on a target: tiled chunks keep their broadcast coefficients
// within 16 KiB (about 500 terms); elsewhere `max_function_ops` as asked.
unsigned function_ops(const TargetDescription& t, unsigned max_function_ops);

// Declaration of a kernel entry in a module that only refers to it (the descriptor).
llvm::Function* declare_cpu_kernel(llvm::Module& m, const KernelSpec& k);

// Whether a kernel hands small calls to a direct form (Options::small_calls): a tiled or
// table-broadcasting kernel sets up a vector per coefficient for every tile or call, which for a
// few rays costs more than the rays; a call of fewer than kDirectVectors ray vectors goes to
// <kernel>.direct instead, the same loop with each coefficient broadcast at its multiply-add
// (chunked: through the chunks' direct forms, chunk_symbol + kDirectSuffix). Same operations in
// the same order, so the same bits.
bool has_direct_form(const TargetDescription& t, const KernelSpec& k, std::size_t num_chunks, bool small_calls);
constexpr unsigned kDirectVectors = 4; // Zen 3: direct ahead below 4-5 vectors, behind from 5-7
inline constexpr const char* kDirectSuffix = ".direct";
llvm::Function* emit_cpu_direct_kernel(llvm::Module& m, const TargetDescription& t, const KernelSpec& k,
                                       const KernelBody& body, const std::vector<NodeRange>& chunks);

// void <kernel>.paths(ptr inputs, ptr outputs, i64 count, ptr tables, i64 num_paths): the
// polyc_paths_fn of the ABI. Per vector of rays, the monomials of a block (at most
// `block_monomials` of them) are computed once, then a loop over the paths multiply-adds each
// path's terms into its outputs (in memory between blocks). The last partial vector goes
// through the one-path kernel, path by path.
std::string paths_kernel_symbol(const KernelSpec& k);
llvm::Function* declare_cpu_paths_kernel(llvm::Module& m, const KernelSpec& k);
llvm::Function* emit_cpu_paths_kernel(llvm::Module& m, const TargetDescription& t, const KernelSpec& k,
                                      const KernelBody& body, unsigned block_monomials);

} // namespace polyc::codegen

// Kernel-body IR: shared monomials in the tree's emission order, multiply-adds into interleaved accumulators.
#include "compiler/codegen/kernel_body.h"

#include <llvm/IR/CallingConv.h>
#include <llvm/IR/Constants.h>
#include <llvm/IR/Intrinsics.h>

#include <unordered_map>

namespace polyc::codegen {

namespace {
// "m.2010" for x^2 y^0 dx^1 dy^0: the exponents, one hex digit per input (dumps read as math).
std::string monomial_name(const MonomialNode& node, int num_inputs) {
  std::string name = "m.";
  for (int v = 0; v < num_inputs; ++v) name += "0123456789abcdef"[node.exponents[v] & 15];
  return name;
}

// `n` consecutive <W x T> values from `mem`, and their stores back (u and the slots in memory).
std::vector<llvm::Value*> load_lanes(llvm::IRBuilder<>& b, llvm::Type* lane, llvm::Value* mem, std::size_t n,
                                     llvm::Align align) {
  std::vector<llvm::Value*> values;
  for (std::size_t i = 0; i < n; ++i)
    values.push_back(b.CreateAlignedLoad(lane, b.CreateConstInBoundsGEP1_64(lane, mem, i), align));
  return values;
}
void store_lanes(llvm::IRBuilder<>& b, llvm::Type* lane, const std::vector<llvm::Value*>& values, llvm::Value* mem,
                 llvm::Align align) {
  for (std::size_t i = 0; i < values.size(); ++i)
    b.CreateAlignedStore(values[i], b.CreateConstInBoundsGEP1_64(lane, mem, i), align);
}

// A product already formed for the monomial `e`, or null.
llvm::Value* find_product(const std::vector<std::pair<poly::Exponents, llvm::Value*>>& products,
                          const poly::Exponents& e) {
  for (const auto& [have, m] : products)
    if (have == e) return m;
  return nullptr;
}

// Reorders the instructions after `before` (from the block's start when null) so that the two
// streams they form, up to `middle` and after it, alternate; each keeps its own order, and neither
// reads the other's values.
void interleave_streams(llvm::BasicBlock& block, llvm::Instruction* before, llvm::Instruction* middle) {
  std::vector<llvm::Instruction*> first, second;
  llvm::Instruction* i = before ? before->getNextNode() : (block.empty() ? nullptr : &block.front());
  bool in_first = i && middle && (!before || middle != before);
  for (; i; i = i->getNextNode()) {
    (in_first ? first : second).push_back(i);
    if (i == middle) in_first = false;
  }
  for (std::size_t k = 0; k < std::max(first.size(), second.size()); ++k)
    for (const auto* stream : {&first, &second})
      if (k < stream->size()) (*stream)[k]->moveBefore(block, block.end());
}

} // namespace

llvm::Type* scalar_type(llvm::LLVMContext& ctx, Precision p) {
  return p == Precision::f64 ? llvm::Type::getDoubleTy(ctx) : llvm::Type::getFloatTy(ctx);
}

llvm::Type* lane_type(llvm::LLVMContext& ctx, const TargetDescription& t) {
  llvm::Type* s = scalar_type(ctx, t.precision);
  if (t.vector_width <= 1) return s;
  return llvm::FixedVectorType::get(s, t.vector_width);
}

unsigned helper_calling_convention(const TargetDescription& t) {
  switch (t.calling_convention) {
  case CallingConvention::c: return llvm::CallingConv::Fast;
  case CallingConvention::spir_kernel:
  case CallingConvention::spir_func: return llvm::CallingConv::SPIR_FUNC;
  }
  return llvm::CallingConv::C;
}

llvm::Value* TableCoefficients::get(llvm::IRBuilder<>& b, std::size_t index) {
  llvm::Type* s = scalar_type(b.getContext(), target_.precision);
  llvm::Value* ptr = b.CreateConstInBoundsGEP1_64(s, table_, index);
  // No invariant.load here on purpose: hoisted out of the ray loop, a hundred broadcast
  // coefficients would only be spilled to the stack; reloading them from the table is as cheap.
  llvm::Value* value = b.CreateAlignedLoad(s, ptr, llvm::Align(scalar_bytes(target_.precision)));
  if (target_.vector_width <= 1) return value;
  return b.CreateVectorSplat(target_.vector_width, value);
}

llvm::Value* FoldedCoefficients::get(llvm::IRBuilder<>& b, std::size_t index) {
  llvm::Type* t = lane_type(b.getContext(), target_);
  double v = table_[index];
  if (target_.precision == Precision::f32) v = static_cast<double>(static_cast<float>(v));
  return llvm::ConstantFP::get(t, v);
}

llvm::Value* KernelBody::multiply_add(llvm::IRBuilder<>& b, llvm::Value* x, llvm::Value* y, llvm::Value* z) const {
  switch (target_.multiply_add) {
  case MultiplyAdd::fmuladd: return b.CreateIntrinsic(llvm::Intrinsic::fmuladd, {x->getType()}, {x, y, z});
  case MultiplyAdd::fma: return b.CreateIntrinsic(llvm::Intrinsic::fma, {x->getType()}, {x, y, z});
  case MultiplyAdd::contract: {
    llvm::FastMathFlags contract;
    contract.setAllowContract(true);
    llvm::Value* p = b.CreateFMul(x, y);
    llvm::cast<llvm::Instruction>(p)->setFastMathFlags(contract);
    llvm::Value* s = b.CreateFAdd(p, z);
    llvm::cast<llvm::Instruction>(s)->setFastMathFlags(contract);
    return s;
  }
  }
  return nullptr;
}

std::vector<llvm::Value*> KernelBody::normalize(llvm::IRBuilder<>& b, std::span<llvm::Value* const> physical,
                                                CoefficientSource& c) const {
  std::vector<llvm::Value*> u;
  for (std::size_t i = 0; i < physical.size(); ++i) {
    u.push_back(multiply_add(b, physical[i], c.get(b, 2 * i), c.get(b, 2 * i + 1)));
    u.back()->setName("u" + std::to_string(i));
  }
  return u;
}

std::vector<llvm::Value*> KernelBody::start(llvm::IRBuilder<>& b, CoefficientSource& c) const {
  llvm::Type* t = lane_type(b.getContext(), target_);
  std::vector<llvm::Value*> slots(num_accumulator_slots(), llvm::ConstantFP::get(t, 0.0));
  const std::size_t header = 2 * static_cast<std::size_t>(kernel_.pattern.num_inputs);
  for (const MonomialNode::Use& use : kernel_.tree.nodes()[0].uses)
    slots[use.output * accumulators_] = c.get(b, header + use.term);
  return slots;
}

std::size_t KernelBody::walk_length() const {
  return kernel_.walk == Walk::horner ? kernel_.horner.units().size() : kernel_.tree.emission_order().size();
}

llvm::Value* KernelBody::horner_value(llvm::IRBuilder<>& b, std::span<llvm::Value* const> u, int id,
                                      CoefficientSource& c, const Products& products) const {
  const auto& nodes = kernel_.horner.nodes();
  const HornerNode& node = nodes[static_cast<std::size_t>(id)];
  const std::size_t header = 2 * static_cast<std::size_t>(kernel_.pattern.num_inputs);
  if (node.children.empty()) return c.get(b, header + static_cast<std::size_t>(node.term));
  llvm::Value* value = nullptr;
  auto fold = [&](int child) {
    const HornerNode& ch = nodes[static_cast<std::size_t>(child)];
    llvm::Value* v = horner_value(b, u, child, c, products);
    llvm::Value* x = u[static_cast<std::size_t>(ch.variable)];
    if (ch.variable2 >= 0) x = find_product(products, HornerForest::pair_exponents(ch)); // a prefix skipped
    if (value) value = multiply_add(b, x, v, value);
    else if (node.term >= 0) value = multiply_add(b, x, v, c.get(b, header + static_cast<std::size_t>(node.term)));
    else value = b.CreateFMul(x, v);
  };
  // Subtrees first, then the leaves: a leaf's coefficient is a memory operand of its multiply-add.
  for (bool leaves : {false, true})
    for (int child : node.children)
      if (nodes[static_cast<std::size_t>(child)].children.empty() == leaves) fold(child);
  return value;
}

KernelBody::Products KernelBody::pair_products(llvm::IRBuilder<>& b, std::span<llvm::Value* const> u) const {
  Products products;
  for (const HornerForest::PairProduct& p : kernel_.horner.pair_products())
    products.emplace_back(p.exponents,
                          b.CreateFMul(u[static_cast<std::size_t>(p.first)], u[static_cast<std::size_t>(p.second)]));
  return products;
}

llvm::Value* KernelBody::unit_value(llvm::IRBuilder<>& b, std::span<llvm::Value* const> u, const HornerUnit& unit,
                                    CoefficientSource& c, const Products& products) const {
  const HornerNode& node = kernel_.horner.nodes()[static_cast<std::size_t>(unit.node)];
  const std::size_t header = 2 * static_cast<std::size_t>(kernel_.pattern.num_inputs);
  return unit.own_term_only ? c.get(b, header + static_cast<std::size_t>(node.term))
                            : horner_value(b, u, unit.node, c, products);
}

llvm::Value* KernelBody::add_unit(llvm::IRBuilder<>& b, std::span<llvm::Value* const> u, const HornerUnit& unit,
                                  llvm::Value* value, Products& products, llvm::Value* sum) const {
  const HornerNode& node = kernel_.horner.nodes()[static_cast<std::size_t>(unit.node)];
  // The unit's monomial: for the roots' children an input; deeper (split subtrees) a product,
  // formed innermost variable last and shared within the range.
  const std::vector<int>& order = kernel_.horner.variable_order(static_cast<std::size_t>(unit.output));
  auto monomial = [&](auto&& self, const poly::Exponents& e) -> llvm::Value* {
    int last = -1, degree = 0;
    for (int v : order)
      if (e[static_cast<std::size_t>(v)] > 0) last = v, degree += e[static_cast<std::size_t>(v)];
    if (degree == 1) return u[static_cast<std::size_t>(last)];
    if (llvm::Value* m = find_product(products, e)) return m;
    poly::Exponents p = e;
    --p[static_cast<std::size_t>(last)];
    llvm::Value* m = b.CreateFMul(self(self, p), u[static_cast<std::size_t>(last)]);
    products.emplace_back(e, m);
    return m;
  };
  return multiply_add(b, monomial(monomial, node.exponents), value, sum);
}

void KernelBody::accumulate(llvm::IRBuilder<>& b, std::span<llvm::Value* const> u, NodeRange range,
                            CoefficientSource& c, std::vector<llvm::Value*>& slots) const {
  if (kernel_.walk == Walk::horner) {
    Products products = pair_products(b, u);
    for (std::size_t k = range.first; k < range.second; ++k) {
      const HornerUnit& unit = kernel_.horner.units()[k];
      llvm::Value*& sum = slots[static_cast<std::size_t>(unit.output) * accumulators_];
      sum = add_unit(b, u, unit, unit_value(b, u, unit, c, products), products, sum);
    }
    return;
  }
  const auto& nodes = kernel_.tree.nodes();
  const auto& order = kernel_.tree.emission_order();
  const std::size_t header = 2 * static_cast<std::size_t>(kernel_.pattern.num_inputs);
  std::unordered_map<int, llvm::Value*> value; // monomial values of this range (and ancestors)
  auto monomial = [&](auto&& self, int id) -> llvm::Value* {
    if (auto it = value.find(id); it != value.end()) return it->second;
    const MonomialNode& node = nodes[id];
    llvm::Value* v = node.degree == 1 ? u[node.variable]
                                      : b.CreateFMul(self(self, node.parent), u[node.variable],
                                                     monomial_name(node, kernel_.pattern.num_inputs));
    value.emplace(id, v);
    return v;
  };
  // Round robin over each output's partial sums, so consecutive multiply-adds of one output are
  // independent (a single chain per output is bound by the FMA latency).
  std::vector<unsigned> next(kernel_.pattern.outputs.size(), 0);
  for (std::size_t k = range.first; k < range.second; ++k) {
    int id = order[k];
    if (id == 0) continue; // constant terms are in start()
    llvm::Value* m = monomial(monomial, id);
    for (const MonomialNode::Use& use : nodes[id].uses) {
      std::size_t slot = use.output * accumulators_ + next[use.output]++ % accumulators_;
      slots[slot] = multiply_add(b, c.get(b, header + use.term), m, slots[slot]);
    }
  }
}

KernelBody::MonomialValues KernelBody::monomials(llvm::IRBuilder<>& b, std::span<llvm::Value* const> u,
                                                 NodeRange range) const {
  const auto& nodes = kernel_.tree.nodes();
  const auto& order = kernel_.tree.emission_order();
  MonomialValues value(nodes.size(), nullptr);
  auto monomial = [&](auto&& self, int id) -> llvm::Value* {
    if (value[id]) return value[id];
    const MonomialNode& node = nodes[id];
    value[id] = node.degree == 1 ? u[node.variable]
                                 : b.CreateFMul(self(self, node.parent), u[node.variable],
                                                monomial_name(node, kernel_.pattern.num_inputs));
    return value[id];
  };
  for (std::size_t k = range.first; k < range.second; ++k)
    if (order[k] != 0) monomial(monomial, order[k]);
  return value;
}

void KernelBody::accumulate_terms(llvm::IRBuilder<>& b, const MonomialValues& values, NodeRange range,
                                  CoefficientSource& c, std::vector<llvm::Value*>& slots) const {
  const auto& nodes = kernel_.tree.nodes();
  const auto& order = kernel_.tree.emission_order();
  const std::size_t header = 2 * static_cast<std::size_t>(kernel_.pattern.num_inputs);
  std::vector<unsigned> next(kernel_.pattern.outputs.size(), 0);
  for (std::size_t k = range.first; k < range.second; ++k) {
    int id = order[k];
    if (id == 0) continue;
    for (const MonomialNode::Use& use : nodes[id].uses) {
      std::size_t slot = use.output * accumulators_ + next[use.output]++ % accumulators_;
      slots[slot] = multiply_add(b, c.get(b, header + use.term), values[id], slots[slot]);
    }
  }
}

void KernelBody::accumulate_terms_pair(llvm::IRBuilder<>& b, const MonomialValues& values_a,
                                       const MonomialValues& values_b, NodeRange range, CoefficientSource& c,
                                       const std::vector<bool>& group, std::vector<llvm::Value*>& slots_a,
                                       std::vector<llvm::Value*>& slots_b) const {
  const auto& nodes = kernel_.tree.nodes();
  const auto& order = kernel_.tree.emission_order();
  const std::size_t header = 2 * static_cast<std::size_t>(kernel_.pattern.num_inputs);
  std::vector<unsigned> next(kernel_.pattern.outputs.size(), 0);
  for (std::size_t k = range.first; k < range.second; ++k) {
    int id = order[k];
    if (id == 0) continue;
    for (const MonomialNode::Use& use : nodes[id].uses) {
      if (!group[use.output]) continue;
      std::size_t slot = use.output * accumulators_ + next[use.output]++ % accumulators_;
      llvm::Value* coefficient = c.get(b, header + use.term);
      slots_a[slot] = multiply_add(b, coefficient, values_a[id], slots_a[slot]);
      slots_b[slot] = multiply_add(b, coefficient, values_b[id], slots_b[slot]);
    }
  }
}

std::vector<bool> KernelBody::outputs_in(NodeRange range) const {
  std::vector<bool> touched(kernel_.pattern.outputs.size(), false);
  const auto& order = kernel_.tree.emission_order();
  for (std::size_t k = range.first; k < range.second; ++k)
    if (order[k] != 0)
      for (const MonomialNode::Use& use : kernel_.tree.nodes()[order[k]].uses) touched[use.output] = true;
  return touched;
}

std::vector<NodeRange> KernelBody::monomial_blocks(unsigned max_monomials) const {
  const auto& order = kernel_.tree.emission_order();
  std::vector<NodeRange> blocks;
  std::size_t begin = 0, count = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (count == max_monomials) {
      blocks.push_back({begin, k});
      begin = k;
      count = 0;
    }
    count += order[k] != 0;
  }
  blocks.push_back({begin, order.size()});
  return blocks;
}

std::vector<llvm::Value*> KernelBody::finish(llvm::IRBuilder<>& b, const std::vector<llvm::Value*>& slots) const {
  std::vector<llvm::Value*> out;
  for (std::size_t o = 0; o < kernel_.pattern.outputs.size(); ++o) {
    // Pairwise, so the combining adds are also independent.
    std::vector<llvm::Value*> part(slots.begin() + o * accumulators_, slots.begin() + (o + 1) * accumulators_);
    while (part.size() > 1) {
      std::vector<llvm::Value*> next;
      for (std::size_t i = 0; i + 1 < part.size(); i += 2) next.push_back(b.CreateFAdd(part[i], part[i + 1]));
      if (part.size() % 2) next.push_back(part.back());
      part = std::move(next);
    }
    out.push_back(part[0]);
  }
  return out;
}

std::vector<NodeRange> KernelBody::chunks(unsigned max_ops) const {
  std::vector<std::size_t> cost; // operations per position of the walk
  if (kernel_.walk == Walk::horner) {
    // A multiply-add and (at most) a coefficient load per node, and the monomial's products.
    for (const HornerUnit& unit : kernel_.horner.units())
      cost.push_back(kernel_.horner.unit_operations(unit) +
                     (unit.own_term_only ? 1 : static_cast<std::size_t>(kernel_.horner.nodes()[unit.node].size)));
  } else {
    // A multiply for the monomial, a load (or constant) and a multiply-add per term.
    for (int id : kernel_.tree.emission_order()) {
      const MonomialNode& node = kernel_.tree.nodes()[id];
      cost.push_back((node.degree >= 2) + 2 * node.uses.size());
    }
  }
  std::vector<NodeRange> ranges;
  std::size_t begin = 0, ops = 0;
  for (std::size_t k = 0; k < cost.size(); ++k) {
    if (ops > 0 && ops + cost[k] > max_ops) {
      ranges.push_back({begin, k});
      begin = k;
      ops = 0;
    }
    ops += cost[k];
  }
  ranges.push_back({begin, cost.size()});
  return ranges;
}

std::string kernel_symbol(const KernelSpec& k) { return "polyc_" + k.name; }
std::string chunk_symbol(const KernelSpec& k, std::size_t chunk) {
  return "polyc_" + k.name + ".c" + std::to_string(chunk);
}

std::vector<llvm::Value*> KernelBody::evaluate(llvm::IRBuilder<>& b, llvm::Module& m,
                                               std::span<llvm::Value* const> physical, CoefficientSource& c,
                                               const std::vector<NodeRange>& chunks, llvm::Value* u_mem,
                                               llvm::Value* slot_mem, llvm::Value* table,
                                               const std::string& chunk_suffix) const {
  std::vector<llvm::Value*> u = normalize(b, physical, c);
  std::vector<llvm::Value*> slots = start(b, c);
  if (chunks.size() <= 1) {
    accumulate(b, u, {0, walk_length()}, c, slots);
    return finish(b, slots);
  }
  llvm::Type* lane = lane_type(m.getContext(), target_);
  const llvm::Align align(scalar_bytes(target_.precision) * std::max(1u, target_.vector_width));
  store_lanes(b, lane, u, u_mem, align);
  store_lanes(b, lane, slots, slot_mem, align);
  for (std::size_t k = 0; k < chunks.size(); ++k) {
    llvm::Function* chunk = declare_chunk_function(m, chunk_symbol(kernel_, k) + chunk_suffix);
    llvm::CallInst* call = b.CreateCall(chunk, {u_mem, slot_mem, table});
    call->setCallingConv(chunk->getCallingConv());
  }
  return finish(b, load_lanes(b, lane, slot_mem, slots.size(), align));
}

llvm::Function* KernelBody::declare_chunk_function(llvm::Module& m, const std::string& name, bool tiled) const {
  if (llvm::Function* f = m.getFunction(name)) return f;
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Type* ptr = llvm::PointerType::get(ctx, 0);
  llvm::Type* table = llvm::PointerType::get(ctx, target_.pointer_address_space);
  std::vector<llvm::Type*> params{ptr, ptr, table};
  if (tiled) params = {ptr, ptr, ptr, ptr, llvm::Type::getInt64Ty(ctx)};
  auto* type = llvm::FunctionType::get(llvm::Type::getVoidTy(ctx), params, false);
  llvm::Function* f = llvm::Function::Create(type, llvm::Function::ExternalLinkage, name, m);
  f->setCallingConv(helper_calling_convention(target_));
  f->setVisibility(llvm::GlobalValue::HiddenVisibility);
  f->addFnAttr(llvm::Attribute::NoUnwind);
  f->addFnAttr(llvm::Attribute::NoInline); // the point of a chunk is a separate function
  return f;
}

std::vector<std::size_t> KernelBody::chunk_terms(NodeRange range, bool constants) const {
  const auto& nodes = kernel_.tree.nodes();
  const auto& order = kernel_.tree.emission_order();
  const std::size_t header = 2 * static_cast<std::size_t>(kernel_.pattern.num_inputs);
  std::vector<std::size_t> terms;
  if (constants)
    for (const MonomialNode::Use& use : nodes[0].uses) terms.push_back(header + use.term);
  if (kernel_.walk == Walk::horner) {
    const auto& hn = kernel_.horner.nodes();
    // The order horner_value() reads them in: a node's own term at its first fold.
    auto visit = [&](auto&& self, int id) -> void {
      const HornerNode& node = hn[static_cast<std::size_t>(id)];
      if (node.children.empty()) {
        terms.push_back(header + static_cast<std::size_t>(node.term));
        return;
      }
      bool folded = false;
      for (bool leaves : {false, true})
        for (int child : node.children) {
          if (hn[static_cast<std::size_t>(child)].children.empty() != leaves) continue;
          self(self, child);
          if (!folded && node.term >= 0) terms.push_back(header + static_cast<std::size_t>(node.term));
          folded = true;
        }
    };
    for (std::size_t k = range.first; k < range.second; ++k) {
      const HornerUnit& unit = kernel_.horner.units()[k];
      if (unit.own_term_only)
        terms.push_back(header + static_cast<std::size_t>(hn[static_cast<std::size_t>(unit.node)].term));
      else visit(visit, unit.node);
    }
    return terms;
  }
  for (std::size_t k = range.first; k < range.second; ++k)
    if (order[k] != 0)
      for (const MonomialNode::Use& use : nodes[order[k]].uses) terms.push_back(header + use.term);
  return terms;
}

namespace {
// A chunk's coefficients as vectors, numbered in the order the chunk reads them.
class ChunkVectors final : public CoefficientSource {
public:
  ChunkVectors(llvm::Type* lane, llvm::Value* vectors, llvm::Align align, const std::vector<std::size_t>& terms)
      : lane_(lane), vectors_(vectors), align_(align) {
    for (std::size_t j = 0; j < terms.size(); ++j) position_.emplace(terms[j], j);
  }
  llvm::Value* get(llvm::IRBuilder<>& b, std::size_t index) override {
    return b.CreateAlignedLoad(lane_, b.CreateConstInBoundsGEP1_64(lane_, vectors_, position_.at(index)), align_);
  }

private:
  llvm::Type* lane_;
  llvm::Value* vectors_;
  llvm::Align align_;
  std::unordered_map<std::size_t, std::size_t> position_;
};
} // namespace

llvm::Function* KernelBody::emit_chunk_function(llvm::Module& m, const std::string& name, NodeRange range,
                                                std::span<const double> folded_table) const {
  llvm::Function* f = declare_chunk_function(m, name);
  llvm::LLVMContext& ctx = m.getContext();
  llvm::IRBuilder<> b(llvm::BasicBlock::Create(ctx, "entry", f));
  llvm::Type* lane = lane_type(ctx, target_);
  llvm::Align align(scalar_bytes(target_.precision) * std::max(1u, target_.vector_width));
  llvm::Value* u_mem = f->getArg(0);
  llvm::Value* slot_mem = f->getArg(1);
  const std::vector<llvm::Value*> u = load_lanes(b, lane, u_mem, kernel_.pattern.num_inputs, align);
  std::vector<llvm::Value*> slots = load_lanes(b, lane, slot_mem, num_accumulator_slots(), align);
  TableCoefficients table(target_, f->getArg(2));
  FoldedCoefficients folded(target_, folded_table);
  CoefficientSource& c = kernel_.folded ? static_cast<CoefficientSource&>(folded) : table;
  accumulate(b, u, range, c, slots);
  store_lanes(b, lane, slots, slot_mem, align);
  b.CreateRetVoid();
  return f;
}

llvm::Function* KernelBody::emit_tiled_chunk_function(llvm::Module& m, const std::string& name, NodeRange range,
                                                      bool first, bool last) const {
  llvm::Function* f = declare_chunk_function(m, name, true);
  llvm::LLVMContext& ctx = m.getContext();
  llvm::IRBuilder<> b(llvm::BasicBlock::Create(ctx, "entry", f));
  if (kernel_.walk == Walk::horner) {
    emit_tiled_horner_chunk(b, f, range, first, last);
    return f;
  }
  llvm::Type* lane = lane_type(ctx, target_);
  llvm::Type* ptr = llvm::PointerType::get(ctx, 0);
  llvm::Align align(scalar_bytes(target_.precision) * std::max(1u, target_.vector_width));
  llvm::Value* u_mem = f->getArg(0);
  llvm::Value* slot_mem = f->getArg(1);
  ChunkVectors c(lane, f->getArg(2), align, chunk_terms(range, first));
  const std::vector<llvm::Value*> u = load_lanes(b, lane, u_mem, kernel_.pattern.num_inputs, align);
  std::vector<llvm::Value*> slots = first ? start(b, c) : load_lanes(b, lane, slot_mem, num_accumulator_slots(), align);
  accumulate(b, u, range, c, slots);
  if (last) {
    const std::vector<llvm::Value*> results = finish(b, slots);
    llvm::Type* t = scalar_type(ctx, target_.precision);
    for (std::size_t o = 0; o < results.size(); ++o) {
      llvm::Value* out = b.CreateAlignedLoad(ptr, b.CreateConstInBoundsGEP1_64(ptr, f->getArg(3), o), llvm::Align(8));
      b.CreateAlignedStore(results[o], b.CreateInBoundsGEP(t, out, f->getArg(4)),
                           llvm::Align(scalar_bytes(target_.precision)));
    }
  } else {
    store_lanes(b, lane, slots, slot_mem, align);
  }
  b.CreateRetVoid();
  return f;
}

// Horner units come output by output, so each output's sum is loaded (or started from its
// constant term) just before its first unit of the chunk and stored just after its last: only the
// sums being added to are live, next to the inputs and the open nodes' values.
void KernelBody::emit_tiled_horner_chunk(llvm::IRBuilder<>& b, llvm::Function* f, NodeRange range, bool first,
                                         bool last) const {
  llvm::LLVMContext& ctx = b.getContext();
  llvm::Type* lane = lane_type(ctx, target_);
  llvm::Type* ptr = llvm::PointerType::get(ctx, 0);
  llvm::Type* t = scalar_type(ctx, target_.precision);
  llvm::Align align(scalar_bytes(target_.precision) * std::max(1u, target_.vector_width));
  llvm::Value* slot_mem = f->getArg(1);
  ChunkVectors c(lane, f->getArg(2), align, chunk_terms(range, first));
  const std::vector<llvm::Value*> u = load_lanes(b, lane, f->getArg(0), kernel_.pattern.num_inputs, align);
  const auto& units = kernel_.horner.units();
  const std::size_t n_out = kernel_.pattern.outputs.size();
  const std::size_t header = 2 * static_cast<std::size_t>(kernel_.pattern.num_inputs);
  std::vector<std::size_t> final_unit(n_out, range.second);
  for (std::size_t k = range.first; k < range.second; ++k) final_unit[static_cast<std::size_t>(units[k].output)] = k;
  auto open = [&](std::size_t o) -> llvm::Value* {
    if (!first) return b.CreateAlignedLoad(lane, b.CreateConstInBoundsGEP1_64(lane, slot_mem, o), align);
    const int term = kernel_.horner.nodes()[static_cast<std::size_t>(kernel_.horner.roots()[o])].term;
    return term >= 0 ? c.get(b, header + static_cast<std::size_t>(term)) : llvm::ConstantFP::get(lane, 0.0);
  };
  auto close = [&](std::size_t o, llvm::Value* sum) {
    if (!last) {
      b.CreateAlignedStore(sum, b.CreateConstInBoundsGEP1_64(lane, slot_mem, o), align);
      return;
    }
    llvm::Value* out = b.CreateAlignedLoad(ptr, b.CreateConstInBoundsGEP1_64(ptr, f->getArg(3), o), llvm::Align(8));
    b.CreateAlignedStore(sum, b.CreateInBoundsGEP(t, out, f->getArg(4)), llvm::Align(scalar_bytes(target_.precision)));
  };
  std::vector<llvm::Value*> sums(n_out, nullptr);
  // The products of two inputs first: the interleaved streams below must not define values that
  // the other one reads.
  Products products = pair_products(b, u);
  // Two units at a time, their values' instruction streams interleaved, so that the scheduler
  // finds independent multiply-adds side by side (Zen 3: 1-2 % at image degrees 5 and 7); then
  // their sums in walk order, so the bits stay those of accumulate().
  llvm::BasicBlock* block = b.GetInsertBlock();
  for (std::size_t k = range.first; k < range.second; k += 2) {
    const std::size_t n = std::min<std::size_t>(2, range.second - k);
    llvm::Instruction* before = block->empty() ? nullptr : &block->back();
    llvm::Value* values[2] = {unit_value(b, u, units[k], c, products), nullptr};
    llvm::Instruction* middle = block->empty() ? nullptr : &block->back();
    if (n == 2) {
      values[1] = unit_value(b, u, units[k + 1], c, products);
      interleave_streams(*block, before, middle);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t o = static_cast<std::size_t>(units[k + i].output);
      if (!sums[o]) sums[o] = open(o);
      sums[o] = add_unit(b, u, units[k + i], values[i], products, sums[o]);
      if (k + i == final_unit[o]) close(o, sums[o]);
    }
  }
  // Outputs this chunk does not add to: the first starts their slots, the last writes them out.
  for (std::size_t o = 0; o < n_out; ++o)
    if (!sums[o] && (first || last)) close(o, open(o));
  b.CreateRetVoid();
}

} // namespace polyc::codegen

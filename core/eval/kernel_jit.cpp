// Native single-object kernels (kernel_jit.h) through asmjit's x86 compiler. Each kernel
// register becomes a virtual register where the code defines it (SSA: once) and stays a memory
// operand in the register file where the C++ side provides it (constants, the time step,
// vector and string fields). Results the C++ side reads afterwards (final values, masks, the
// pending assignments' values) are also stored to the register file.
#include "core/eval/kernel_jit.h"

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>

#include "core/eval/builtins.h"
#include "core/eval/value.h"

#if defined(__x86_64__)
#include <asmjit/x86.h>
#define ACUMEN_JIT 1
#endif

namespace acumen {

#if ACUMEN_JIT

namespace {

using namespace asmjit;

// One runtime for the process (it locks internally); never destroyed, so no kernel can
// outlive it during static destruction.
JitRuntime& runtime() {
  static JitRuntime* rt = new JitRuntime();
  return *rt;
}

class Errors : public ErrorHandler {
 public:
  bool failed = false;
  std::string message;
  void handleError(Error, const char* msg, BaseEmitter*) override {
    if (!failed) message = msg;
    failed = true;
  }
};

// The functions the interpreter calls, as plain function pointers.
double callPow(double a, double b) {
  return std::pow(a, b);
}
double callAtan2(double a, double b) {
  return std::atan2(a, b);
}

// cmpsd predicates.
constexpr uint32_t kCmpEq = 0, kCmpLt = 1, kCmpLe = 2, kCmpNeq = 4;

struct Emitter {
  x86::Compiler& cc;
  const Kernel& k;
  const JitPlan& plan;
  const JitHooks& hooks;
  x86::Gp args, R;
  x86::Gp taken;                     // bit i: pend i was taken (markPends)
  int32_t vecBegin = 0, vecEnd = 0;  // Value::vectorLayout
  std::vector<x86::Xmm> v;           // per kernel register, where has[r]
  std::vector<uint8_t> has;          // defined by the native code (else read from R)
  std::vector<uint8_t> toMem;        // read by the C++ side after the code
  std::vector<int8_t> isConst;
  std::vector<double> constVal;
  Label fail, rebind;
  x86::Mem one64, two64, one128, signMask, absMask;

  Emitter(x86::Compiler& c, const Kernel& kk, const JitPlan& p, const JitHooks& h)
      : cc(c), k(kk), plan(p), hooks(h) {}

  x86::Mem mem(uint32_t r) const { return x86::qword_ptr(R, static_cast<int32_t>(r * 8)); }
  Operand src(uint32_t r) const { return has[r] ? Operand(v[r]) : Operand(mem(r)); }
  x86::Xmm xmm(uint32_t r) {
    if (has[r]) return v[r];
    x86::Xmm t = cc.newXmmSd();
    cc.movsd(t, mem(r));
    return t;
  }
  x86::Xmm copy(uint32_t r) {
    x86::Xmm t = cc.newXmmSd();
    if (has[r])
      cc.movapd(t, v[r]);
    else
      cc.movsd(t, mem(r));
    return t;
  }
  x86::Mem zero64;  // +0.0 in the constant pool
  void def(uint32_t d, const x86::Xmm& t) {
    v[d] = t;
    has[d] = 1;
    if (toMem[d]) cc.movsd(mem(d), t);
  }
  x86::Mem const128(uint64_t bits) {
    uint64_t data[2] = {bits, bits};
    return cc.newConst(ConstPoolScope::kLocal, data, 16);
  }
  x86::Mem const64(double d) {
    uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    return cc.newQWordConst(ConstPoolScope::kLocal, bits);
  }

  void setUp() {
    const size_t n = k.regCount;
    v.resize(n);
    has.assign(n, 0);
    toMem.assign(n, 0);
    isConst.assign(n, 0);
    constVal.assign(n, 0.0);
    for (size_t c = 0; c < k.constRegs.size(); ++c) {
      isConst[k.constRegIndex[c]] = 1;
      constVal[k.constRegIndex[c]] = k.constRegs[c];
    }
    for (const KLoc& l : k.locs) {
      for (uint32_t r : l.final) toMem[r] = 1;
      if ((l.written || l.integrated) && l.dirty != kAlways) toMem[l.dirty] = 1;
    }
    for (const KPend& p : k.pends)
      for (size_t e = 0; e < p.regs.size(); ++e)
        if (!p.isInt[e]) toMem[p.regs[e]] = 1;
    fail = cc.newLabel();
    rebind = cc.newLabel();
    one64 = const64(1.0);
    zero64 = const64(0.0);
    two64 = const64(2.0);
    one128 = const128(0x3ff0000000000000ull);
    signMask = const128(0x8000000000000000ull);
    absMask = const128(0x7fffffffffffffffull);
  }

  x86::Gp arg(size_t offset) {
    x86::Gp p = cc.newIntPtr();
    cc.mov(p, x86::qword_ptr(args, static_cast<int32_t>(offset)));
    return p;
  }
  static x86::Mem entry(const x86::Gp& table, size_t i) {  // the field pointer of entry i
    return x86::qword_ptr(table, static_cast<int32_t>(i * 16));
  }
  static x86::Mem kindOf(const x86::Gp& p, size_t element = 0) {
    return x86::byte_ptr(p, static_cast<int32_t>(element * 16 + Value::kindOffset()));
  }
  static x86::Mem numberOf(const x86::Gp& p, size_t element = 0) {
    return x86::qword_ptr(p, static_cast<int32_t>(element * 16 + Value::payloadOffset()));
  }
  static constexpr uint32_t kDouble = static_cast<uint32_t>(ValueKind::Double);

  // A vector field's elements: `es` gets its first element; jumps to `other` unless `field`
  // holds a vector of `width` values (`unique`: owned by that field alone).
  void vectorElements(const x86::Gp& field, uint32_t width, const x86::Gp& es, const Label& other,
                      bool unique) {
    x86::Gp box = cc.newIntPtr(), end = cc.newIntPtr();
    cc.cmp(kindOf(field), static_cast<uint32_t>(ValueKind::Vector));
    cc.jne(other);
    cc.mov(box, numberOf(field));
    if (unique) {
      cc.cmp(x86::dword_ptr(box), 1);  // the reference count (a plain load is acquire on x86)
      cc.jne(other);
    }
    cc.mov(es, x86::qword_ptr(box, vecBegin));
    cc.mov(end, x86::qword_ptr(box, vecEnd));
    cc.sub(end, es);
    cc.cmp(end, static_cast<int32_t>(width * 16));
    cc.jne(other);
  }

  // The fields: kinds checked (doubles, vectors of doubles), then loaded.
  void loads() {
    if (plan.bases) {  // the objects the bindings were made for, still
      x86::Gp table = arg(offsetof(NativeArgs, bases));
      for (size_t i = 0; i < plan.bases; ++i) {
        x86::Gp field = cc.newIntPtr(), o = cc.newUInt32();
        cc.mov(field, entry(table, i));
        cc.cmp(kindOf(field), static_cast<uint32_t>(ValueKind::ObjRef));
        cc.jne(rebind);
        cc.mov(o, x86::dword_ptr(field, static_cast<int32_t>(Value::payloadOffset())));
        cc.cmp(o, x86::dword_ptr(table, static_cast<int32_t>(i * 16 + 8)));
        cc.jne(rebind);
      }
    }
    if (!plan.vecLoads.empty()) {
      x86::Gp table = arg(offsetof(NativeArgs, vecLoads));
      for (size_t i = 0; i < plan.vecLoads.size(); ++i) {
        x86::Gp field = cc.newIntPtr(), es = cc.newIntPtr();
        cc.mov(field, entry(table, i));
        vectorElements(field, plan.vecLoads[i].width, es, fail, false);
        for (uint32_t e = 0; e < plan.vecLoads[i].width; ++e) {
          cc.cmp(kindOf(es, e), kDouble);
          cc.jne(fail);
          x86::Xmm t = cc.newXmmSd();
          cc.movsd(t, numberOf(es, e));
          def(plan.vecLoads[i].first + e, t);
        }
      }
    }
    if (plan.loads.empty()) return;
    x86::Gp table = arg(offsetof(NativeArgs, numLoads));
    for (size_t i = 0; i < plan.loads.size(); ++i) {
      x86::Gp p = cc.newIntPtr();
      cc.mov(p, entry(table, i));
      cc.cmp(kindOf(p), kDouble);
      cc.jne(fail);
      x86::Xmm t = cc.newXmmSd();
      cc.movsd(t, numberOf(p));
      def(plan.loads[i], t);
    }
  }

  void binary(InstId id, const KInstr& in) {
    x86::Xmm t = copy(in.a);
    cc.emit(id, t, src(in.b));
    def(in.d, t);
  }
  // A NaN result: the lane fails. The interpreter fails only when both operands are NaN (then
  // the tree walk decides which NaN comes out); failing on every NaN sum or product is a
  // superset, so just as exact, and it is one test and one jump to a shared exit, which keeps
  // the code's blocks few (the register allocator's time grows with them).
  void nanCheck(const x86::Xmm& r) {
    cc.ucomisd(r, r);
    cc.jp(fail);
  }
  // d = (x pred y) ? 1.0 : +0.0
  void compare(const KInstr& in, uint32_t x, uint32_t y, uint32_t pred) {
    x86::Xmm t = copy(x);
    cc.emit(x86::Inst::kIdCmpsd, t, src(y), Imm(pred));
    cc.andpd(t, one128);
    def(in.d, t);
  }
  // Jumps to `to` when register r is +0.0 or -0.0 (not for NaN).
  void jumpIfZero(uint32_t r, const Label& to) {
    Label notZero = cc.newLabel();
    cc.ucomisd(xmm(r), zero64);
    cc.jp(notZero);
    cc.je(to);
    cc.bind(notZero);
  }
  void failUnlessEqual(uint32_t a, uint32_t b) {
    cc.emit(x86::Inst::kIdUcomisd, xmm(a), src(b));
    cc.jp(fail);
    cc.jne(fail);
  }
  x86::Xmm call1(uint64_t fn, const x86::Xmm& a) {
    InvokeNode* inv;
    cc.invoke(&inv, fn, FuncSignatureT<double, double>(CallConvId::kHost));
    inv->setArg(0, a);
    x86::Xmm t = cc.newXmmSd();
    inv->setRet(0, t);
    return t;
  }
  x86::Xmm call2(uint64_t fn, const x86::Xmm& a, const x86::Xmm& b) {
    InvokeNode* inv;
    cc.invoke(&inv, fn, FuncSignatureT<double, double, double>(CallConvId::kHost));
    inv->setArg(0, a);
    inv->setArg(1, b);
    x86::Xmm t = cc.newXmmSd();
    inv->setRet(0, t);
    return t;
  }

  void pow(const KInstr& in) {  // x*x is the correctly rounded square, as in builtins.cpp
    x86::Xmm a = xmm(in.a);
    if (isConst[in.b] && constVal[in.b] == 2.0) {
      x86::Xmm t = cc.newXmmSd();
      cc.movapd(t, a);
      cc.mulsd(t, a);
      return def(in.d, t);
    }
    x86::Xmm b = xmm(in.b), t = cc.newXmmSd();
    Label general = cc.newLabel(), done = cc.newLabel();
    cc.ucomisd(b, two64);
    cc.jp(general);
    cc.jne(general);
    cc.movapd(t, a);
    cc.mulsd(t, a);
    cc.jmp(done);
    cc.bind(general);
    cc.movapd(t, call2(reinterpret_cast<uint64_t>(&callPow), a, b));
    cc.bind(done);
    def(in.d, t);
  }

  void select(const KInstr& in) {  // d = c != 0.0 ? a : b, without a branch
    x86::Xmm m = copy(in.c);
    cc.cmpsd(m, zero64, Imm(kCmpNeq));  // all ones where c != 0 (NaN included)
    x86::Xmm t = copy(in.a);
    cc.andpd(t, m);
    cc.andnpd(m, xmm(in.b));
    cc.orpd(t, m);
    def(in.d, t);
  }

  void integrate(const KInstr& in) {  // p = e*h; x + p: the two rounded operations of 8.5
    x86::Xmm p = copy(in.b);
    cc.emit(x86::Inst::kIdMulsd, p, src(in.c));
    x86::Xmm y = copy(in.a);
    cc.addsd(y, p);
    def(in.d, y);
    x86::Xmm u = cc.newXmmSd();  // y - y is +0 for finite y only
    cc.movapd(u, y);
    cc.subsd(u, y);
    cc.ucomisd(u, zero64);
    cc.jp(fail);
    cc.jne(fail);
  }

  // A discrete assignment taken. With at most 64 pends it is only marked here, and settled or
  // handed over after the last test that can fail (settling has an effect: the write stamp),
  // in program order; otherwise it is handed to the C++ side at once (kPend_, which a failed
  // lane discards).
  bool markPends() const { return k.pends.size() <= 64; }
  void pend(const KInstr& in) {
    Label skip = cc.newLabel();
    if (in.c != kAlways) jumpIfZero(in.c, skip);
    if (markPends())
      cc.bts(taken, in.a);
    else
      handOver(in.a);
    cc.bind(skip);
  }
  void handOver(uint32_t pend) {
    x86::Gp m = arg(offsetof(NativeArgs, machine));  // (before the call node)
    InvokeNode* inv;
    cc.invoke(&inv, reinterpret_cast<uint64_t>(hooks.pend),
              FuncSignatureT<void, void*, uint32_t>(CallConvId::kHost));
    inv->setArg(0, m);
    inv->setArg(1, Imm(pend));
  }

  // The marked pends in program order: settled when it is the field's first write in this
  // traversal and writes the bits the field holds (as Machine::discreteWrite does), else handed
  // over; once one was handed over, so are all later ones (the replay keeps their order).
  void settlePends() {
    if (!markPends() || k.pends.empty()) return;
    x86::Gp handedOver = cc.newUInt32();
    cc.xor_(handedOver, handedOver);
    // The tables and the stamps, once for all pends.
    x86::Gp table = arg(offsetof(NativeArgs, pends)), stamps = arg(offsetof(NativeArgs, dStamp));
    x86::Gp index = arg(offsetof(NativeArgs, pendIndex)), epoch = cc.newUInt32();
    cc.mov(epoch, x86::dword_ptr(args, static_cast<int32_t>(offsetof(NativeArgs, dEpoch))));
    for (uint32_t i = 0; i < k.pends.size(); ++i) {
      const JitPlan::Pend& p = plan.pends[i];
      Label next = cc.newLabel(), slow = cc.newLabel();
      cc.bt(taken, i);
      cc.jnc(next);
      if (p.how != JitPlan::Pend::Slow) {
        x86::Gp field = cc.newIntPtr(), abs = cc.newIntPtr();
        cc.test(handedOver, handedOver);
        cc.jnz(slow);
        cc.mov(field, entry(table, i));
        cc.mov(abs, x86::qword_ptr(table, static_cast<int32_t>(i * 16 + 8)));
        cc.cmp(x86::dword_ptr(stamps, abs, 2), epoch);
        cc.je(slow);
        if (p.how == JitPlan::Pend::Int) {
          cc.cmp(kindOf(field), static_cast<uint32_t>(ValueKind::Int));
          cc.jne(slow);
          cc.cmp(x86::dword_ptr(field, static_cast<int32_t>(Value::payloadOffset())), p.value);
          cc.jne(slow);
        } else {
          x86::Gp bits = cc.newUInt64();
          cc.cmp(kindOf(field), kDouble);
          cc.jne(slow);
          if (p.how == JitPlan::Pend::DoubleReg)
            cc.mov(bits, mem(p.reg));  // (a pend's value is in the register file)
          else
            cc.mov(bits, p.bits);
          cc.cmp(bits, numberOf(field));
          cc.jne(slow);
        }
        cc.mov(x86::dword_ptr(stamps, abs, 2), epoch);
        cc.mov(x86::dword_ptr(index, abs, 2), plan.unchanged);
        cc.jmp(next);
      }
      cc.bind(slow);
      cc.mov(handedOver, 1);
      handOver(i);
      cc.bind(next);
    }
  }

  void code() {
    std::vector<Label> ends(k.code.size());
    for (size_t pc = 0; pc < k.code.size(); ++pc)
      if (k.code[pc].op == KOp::EndBlock) ends[pc] = cc.newLabel();
    for (size_t pc = 0; pc < k.code.size(); ++pc) {
      const KInstr& in = k.code[pc];
      switch (in.op) {
        case KOp::Add:
        case KOp::Mul: {
          x86::Xmm t = copy(in.a);
          cc.emit(in.op == KOp::Add ? x86::Inst::kIdAddsd : x86::Inst::kIdMulsd, t, src(in.b));
          def(in.d, t);
          nanCheck(t);
          break;
        }
        case KOp::Sub:
          binary(x86::Inst::kIdSubsd, in);
          break;
        case KOp::Div:
          binary(x86::Inst::kIdDivsd, in);
          break;
        case KOp::Pow:
          pow(in);
          break;
        case KOp::Neg:
        case KOp::Abs: {
          x86::Xmm t = copy(in.a);
          if (in.op == KOp::Neg)
            cc.xorpd(t, signMask);
          else
            cc.andpd(t, absMask);
          def(in.d, t);
          break;
        }
        case KOp::Math1:
          def(in.d, call1(reinterpret_cast<uint64_t>(mathFunction(static_cast<Builtin>(in.fn))),
                          xmm(in.a)));
          break;
        case KOp::Atan2:
          def(in.d, call2(reinterpret_cast<uint64_t>(&callAtan2), xmm(in.a), xmm(in.b)));
          break;
        case KOp::Lt:
          compare(in, in.a, in.b, kCmpLt);
          break;
        case KOp::Gt:
          compare(in, in.b, in.a, kCmpLt);
          break;
        case KOp::Le:
          compare(in, in.a, in.b, kCmpLe);
          break;
        case KOp::Ge:
          compare(in, in.b, in.a, kCmpLe);
          break;
        case KOp::Eq:
          compare(in, in.a, in.b, kCmpEq);
          break;
        case KOp::Ne:  // unordered counts as not equal, like !(a == b)
          compare(in, in.a, in.b, kCmpNeq);
          break;
        case KOp::And:  // booleans are 0.0 / 1.0
          binary(x86::Inst::kIdMulsd, in);
          break;
        case KOp::Or: {  // std::max(a, b) is a < b ? b : a, which is maxsd(b, a)
          x86::Xmm t = copy(in.b);
          cc.emit(x86::Inst::kIdMaxsd, t, src(in.a));
          def(in.d, t);
          break;
        }
        case KOp::Not: {
          x86::Xmm t = cc.newXmmSd();
          cc.movsd(t, one64);
          cc.emit(x86::Inst::kIdSubsd, t, src(in.a));
          def(in.d, t);
          break;
        }
        case KOp::Select:
          select(in);
          break;
        case KOp::FailNe: {
          Label skip = cc.newLabel();
          if (in.c != kAlways) jumpIfZero(in.c, skip);
          failUnlessEqual(in.a, in.b);
          cc.bind(skip);
          break;
        }
        case KOp::FailIf: {
          Label skip = cc.newLabel();
          jumpIfZero(in.a, skip);
          cc.jmp(fail);
          cc.bind(skip);
          break;
        }
        case KOp::Pend:
          pend(in);
          break;
        case KOp::Integrate:
          integrate(in);
          break;
        case KOp::Block:
          jumpIfZero(in.a, ends[in.b]);
          break;
        case KOp::EndBlock:
          cc.bind(ends[pc]);
          break;
      }
    }
  }

  // A result for a store: the register file has it (toMem), so the virtual registers can die
  // with their last use in the code.
  x86::Xmm result(uint32_t r) {
    if (!toMem[r]) return xmm(r);
    x86::Xmm t = cc.newXmmSd();
    cc.movsd(t, mem(r));
    return t;
  }

  // Where a store is masked: skip it unless its dirty register is not 0.0.
  void skipIfClean(const JitPlan::Store& st, const Label& skip) {
    if (st.dirty != kAlways) jumpIfZero(st.dirty, skip);
  }

  // The stamp checks (the only tests that can still fail), then the stores.
  void stores() {
    if (plan.stores.empty()) return;
    x86::Gp table = arg(offsetof(NativeArgs, stores));
    x86::Gp stamps = arg(offsetof(NativeArgs, eStamp)), epoch = cc.newUInt32();
    cc.mov(epoch, x86::dword_ptr(args, static_cast<int32_t>(offsetof(NativeArgs, eEpoch))));
    for (size_t i = 0; i < plan.stores.size(); ++i) {
      if (!plan.stores[i].checkStamp) continue;
      Label skip = cc.newLabel();
      skipIfClean(plan.stores[i], skip);
      x86::Gp abs = cc.newIntPtr();
      cc.mov(abs, x86::qword_ptr(table, static_cast<int32_t>(i * 16 + 8)));
      cc.cmp(x86::dword_ptr(stamps, abs, 2), epoch);
      cc.je(fail);
      cc.bind(skip);
    }
    for (size_t i = 0; i < plan.stores.size(); ++i) {
      const JitPlan::Store& st = plan.stores[i];
      Label skip = cc.newLabel();
      skipIfClean(st, skip);
      x86::Gp field = cc.newIntPtr();
      cc.mov(field, entry(table, i));
      if (st.vec)
        storeVector(field, st.regs);
      else if (st.isDouble)
        cc.movsd(numberOf(field), result(st.regs[0]));
      else
        storeNumber(field, st.regs[0]);
      if (st.setStamp) {
        x86::Gp abs = cc.newIntPtr();
        cc.mov(abs, x86::qword_ptr(table, static_cast<int32_t>(i * 16 + 8)));
        cc.mov(x86::dword_ptr(stamps, abs, 2), epoch);
      }
      cc.bind(skip);
    }
  }

  // A number into a field of any kind: in place when it holds a double (the steady state).
  void storeNumber(const x86::Gp& field, uint32_t reg) {
    x86::Xmm x = result(reg);
    Label other = cc.newLabel(), done = cc.newLabel();
    cc.cmp(kindOf(field), kDouble);
    cc.jne(other);
    cc.movsd(numberOf(field), x);
    cc.jmp(done);
    cc.bind(other);
    InvokeNode* inv;
    cc.invoke(&inv, reinterpret_cast<uint64_t>(hooks.setReal),
              FuncSignatureT<void, void*, double>(CallConvId::kHost));
    inv->setArg(0, field);
    inv->setArg(1, x);
    cc.bind(done);
  }

  // A vector of numbers: in place when the field alone owns a vector of doubles of that
  // length (the steady state), else into the elements hooks.vecForWrite provides.
  void storeVector(const x86::Gp& field, const std::vector<uint32_t>& regs) {
    const uint32_t width = static_cast<uint32_t>(regs.size());
    x86::Gp es = cc.newIntPtr();
    Label other = cc.newLabel(), done = cc.newLabel();
    vectorElements(field, width, es, other, true);
    for (uint32_t e = 0; e < width; ++e) {
      cc.cmp(kindOf(es, e), kDouble);
      cc.jne(other);
    }
    for (uint32_t e = 0; e < width; ++e) cc.movsd(numberOf(es, e), result(regs[e]));
    cc.jmp(done);
    cc.bind(other);
    InvokeNode* inv;
    cc.invoke(&inv, reinterpret_cast<uint64_t>(hooks.vecForWrite),
              FuncSignatureT<void*, void*, uint32_t>(CallConvId::kHost));
    inv->setArg(0, field);
    inv->setArg(1, Imm(width));
    inv->setRet(0, es);
    for (uint32_t e = 0; e < width; ++e) {
      cc.mov(kindOf(es, e), kDouble);
      cc.movsd(numberOf(es, e), result(regs[e]));
    }
    cc.bind(done);
  }
};

}  // namespace

NativeKernel::~NativeKernel() {
  runtime().release(fn_);
}

bool jitAvailable() {
  return true;
}

std::unique_ptr<NativeKernel> compileNative(const Kernel& k, const JitPlan& plan,
                                            const JitHooks& hooks, std::string* error,
                                            bool dumpAssembly) {
  int32_t vecBegin = 0, vecEnd = 0;
  if (!Value::vectorLayout(vecBegin, vecEnd) && (!plan.vecLoads.empty() || [&] {
        for (const JitPlan::Store& st : plan.stores)
          if (st.vec) return true;
        return false;
      }())) {
    if (error) *error = "this standard library's vectors are laid out differently";
    return nullptr;
  }
  CodeHolder code;
  Errors errors;
  code.init(runtime().environment());
  code.setErrorHandler(&errors);
  FileLogger logger(stderr);  // EngineOptions::jitDump: the machine code, as assembly
  if (dumpAssembly) code.setLogger(&logger);
  x86::Compiler cc(&code);
  FuncNode* f = cc.addFunc(FuncSignatureT<uint32_t, const void*>(CallConvId::kHost));
  Emitter e(cc, k, plan, hooks);
  e.vecBegin = vecBegin;
  e.vecEnd = vecEnd;
  e.args = cc.newIntPtr("args");
  f->setArg(0, e.args);
  e.R = cc.newIntPtr("R");
  cc.mov(e.R, x86::qword_ptr(e.args, static_cast<int32_t>(offsetof(NativeArgs, R))));
  e.setUp();
  e.taken = cc.newUInt64("taken");
  cc.xor_(e.taken, e.taken);
  e.loads();
  e.code();
  e.stores();
  e.settlePends();
  x86::Gp rv = cc.newUInt32("rv");
  cc.xor_(rv, rv);
  cc.ret(rv);
  cc.bind(e.fail);
  cc.mov(rv, kNativeFailed);
  cc.ret(rv);
  cc.bind(e.rebind);
  cc.mov(rv, kNativeRebind);
  cc.ret(rv);
  cc.endFunc();
  cc.finalize();
  KernelNativeFn fn = nullptr;
  if (!errors.failed && runtime().add(&fn, &code) != kErrorOk) {
    errors.failed = true;
    errors.message = "the runtime refused the code";
  }
  if (errors.failed || !fn) {
    if (error) *error = errors.message;
    return nullptr;
  }
  return std::make_unique<NativeKernel>(fn, code.codeSize());
}

#else  // no native code generator for this architecture: kernels stay interpreted

NativeKernel::~NativeKernel() = default;
bool jitAvailable() {
  return false;
}
std::unique_ptr<NativeKernel> compileNative(const Kernel&, const JitPlan&, const JitHooks&,
                                            std::string* error, bool) {
  if (error) *error = "no native code generator for this architecture";
  return nullptr;
}

#endif

}  // namespace acumen

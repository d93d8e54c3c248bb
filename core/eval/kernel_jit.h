// Native code for single-object kernels (kernel.h): the register code of one kernel, with the
// guarded loads of its number fields and the stores of its plain number fields, translated to
// x86-64 machine code by asmjit's compiler (virtual registers, register allocation).
//
// The native code performs exactly the operations of the direct-threaded interpreter
// (Machine::kernelCode1): the same IEEE double instructions in the same operand order, the same
// libm functions, and the same failure tests, so a run is bit for bit the one the interpreter
// and the tree walk make. Anything it does not handle itself (vector and string fields, masked
// or stamped stores, the pending assignments' replay) stays with the C++ code around it, which
// reads the registers it needs from the register file.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/eval/kernel.h"

namespace acumen {

class Value;

// What the C++ side hands over for one run (the bindings change between runs, the code does
// not). Each table is an array of 16-byte entries whose first 8 bytes point to a field (the
// KernelSlot tables): `numLoads[i]` holds the double JitPlan::loads[i] is read from,
// `vecLoads[i]` the vector of JitPlan::vecLoads[i]; `stores[i]` is the field of
// JitPlan::stores[i] and, in its second 8 bytes, the field's absolute slot (for the stamps);
// `bases[i]` is the field holding the i-th other object the kernel reads (Kernel::bases) and,
// in its second 8 bytes, the store index the bindings were made for.
struct NativeArgs {
  double* R;  // the register file (constants, results the C++ side reads)
  const void* bases;
  const void* numLoads;
  const void* vecLoads;
  const void* stores;
  uint32_t* eStamp;  // per absolute slot: the continuous traversal that last wrote it
  uint32_t eEpoch;   // this traversal
  void* machine;     // for the hooks
  // Discrete assignments (JitPlan::pends): `pends[i]` is the field of pend i and its absolute
  // slot; dStamp / dEpoch / pendIndex are Machine's discrete write stamps.
  const void* pends;
  uint32_t* dStamp;
  uint32_t dEpoch;
  uint32_t* pendIndex;
};
// 0 on success, 1 when the lane failed, 2 when a base field holds another object than the
// bindings were made for (in both cases nothing was written).
inline constexpr uint32_t kNativeOk = 0, kNativeFailed = 1, kNativeRebind = 2;
using KernelNativeFn = uint32_t (*)(const NativeArgs* args);

struct JitHooks {
  void (*pend)(void* machine, uint32_t pend);  // a discrete assignment taken
  void (*setReal)(Value* dst, double v);       // a field that held something else
  // Elements of `width` numbers owned by field `dst` alone, ready to be overwritten (a new
  // vector when the field holds anything else).
  Value* (*vecForWrite)(Value* dst, uint32_t width);
};

struct JitPlan {
  struct VecLoad {
    uint32_t first, width;  // registers first .. first + width - 1
  };
  struct Store {
    std::vector<uint32_t> regs;  // the final value (elements of a vector)
    bool vec = false;
    bool isDouble = false;     // the code loaded it as a double: only the number changes
    uint32_t dirty = kAlways;  // register: stored only where it is not 0.0
    bool checkStamp = false;   // the lane fails when another object wrote it in this traversal
    bool setStamp = false;     // an equation's write: stamped
  };
  size_t bases = 0;               // entries of NativeArgs::bases
  std::vector<uint32_t> loads;    // registers the code loads itself (double fields)
  std::vector<VecLoad> vecLoads;  // vectors of doubles the code loads itself
  std::vector<Store> stores;      // every store of the kernel
  // Per Kernel::pends entry: whether the code may settle it itself when it writes the bits the
  // field holds already (a number; FIX-14: then it is not pending, Machine::discreteWrite).
  struct Pend {
    enum : uint8_t { Slow, Int, DoubleReg, DoubleConst } how = Slow;
    int32_t value = 0;  // Int
    uint32_t reg = 0;   // DoubleReg
    uint64_t bits = 0;  // DoubleConst
  };
  std::vector<Pend> pends;
  uint32_t unchanged = 0;  // Machine::kUnchanged
};

// A kernel's native code; releases it when destroyed.
class NativeKernel {
 public:
  explicit NativeKernel(KernelNativeFn fn, size_t bytes) : fn_(fn), bytes_(bytes) {}
  ~NativeKernel();
  NativeKernel(const NativeKernel&) = delete;
  NativeKernel& operator=(const NativeKernel&) = delete;
  KernelNativeFn fn() const { return fn_; }
  size_t bytes() const { return bytes_; }

 private:
  KernelNativeFn fn_;
  size_t bytes_;
};

// True when this build and machine can run native kernels.
bool jitAvailable();

// Compiles kernel `k` (single object, stride 1) with `plan`; nullptr when the JIT is
// unavailable or fails (the interpreter then runs the kernel). `error` gets asmjit's message;
// `dumpAssembly` prints the generated code on stderr.
std::unique_ptr<NativeKernel> compileNative(const Kernel& k, const JitPlan& plan,
                                            const JitHooks& hooks, std::string* error = nullptr,
                                            bool dumpAssembly = false);

}  // namespace acumen

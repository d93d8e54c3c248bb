// Benchmark: the paper's QuadCopter (section "Acumen Model for Quadcopter", verbatim) with a PID
// hover controller in Main, Traditional semantics, h = 1e-4, 20 s. Prints the engine's time as
// a ratio against a hand-written C++ loop of the same model (same semi-implicit Euler scheme,
// same traversal order, same order of operations), run in the same process, and checks that
// both final states are bit-identical.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

#include "bench/bench_support.h"

using namespace acumen;

// %s, %g, %s: Main's _3D (with `3d`), the end time (`quadcopter_bench END [3d]`; default 20 s).
static const char* kModel = R"(
class QuadCopter(P,phi,theta,psi)
private
  g := 9.81;     m := 0.468;
  l := 0.225;    k := 2.98*10^(-6);
  b := 1.140*10^(-7);
  IM := 3.357*10^(-5);
  Ixx := 4.856*10^(-3);
  Iyy := 4.856*10^(-3);
  Izz := 8.801*10^(-3);
  Ax  := 0.25;  Ay  := 0.25;
  Az  := 0.25;
  w1 := 0;  w2:= 0;   w3 := 0;
  w4 := 0;  wT := 0;  f1 := 0;
  f2 := 0;  f3 := 0;  f4 := 0;
  TM1 := 0; TM2 := 0; T := 0;
  TM3 := 0; TM4 := 0;
  P' := [0,0,0];    P'' := [0,0,0];
  phi' := 0; theta' := 0; psi' := 0;
  phi'' := 0; theta'' := 0; psi'' := 0;
  p := 0; q := 0; r := 0; p' := 0;
  q' := 0; r' := 0; Ch:=0; Sh:=0;
  Sp:=0; Cp:=0; St:=0; Ct:=0; Tt:=0
end
  T = k* (w1^2 + w2^2 + w3^2 + w4^2);
  f1 = k * w1^2; TM1 = b * w1^2;
  f2 = k * w2^2; TM2 = b * w2^2;
  f3 = k * w3^2; TM3 = b * w3^2;
  f4 = k * w4^2; TM4 = b * w4^2;
  wT = w1 - w2 + w3 - w4;

  Ch = cos(phi); Sh = sin(phi);
  Sp = sin(psi); Cp = cos(psi);
  St = sin(theta); Ct = cos(theta);
  Tt = tan(theta);

  P'' = -g * [0,0,1] + T/m
   *[Cp*St*Ch+Sp*Sh,Sp*St*Ch-Cp*Sh,Ct*Ch]
   -1/m*[Ax*dot(P',[1,0,0]),
         Ay*dot(P',[0,1,0]),
         Az*dot(P',[0,0,1])];
  p' = (Iyy-Izz)*q*r/Ixx - IM*q/Ixx*wT
   + l*k*(w4^2 - w2^2)/Ixx;
  q' = (Izz-Ixx)*p*r/Iyy-IM*(-p)/Iyy*wT
   + l*k*(w3^2 -w1^2)/Iyy;
  r' = (Ixx - Iyy)*p*q/Izz  + b*(w1^2
   + w2^2 -w3^2 -w4^2)/Izz;
  phi'' = (phi'*Ch*Tt+ theta'*Sh/Ct^2)*q
   + (-phi'*Sh*Ct+theta'*Ch/Ct^2)*r
   + (p'+q'*Sh*Tt+r'*Ch*Tt);
  theta'' = (-phi'*Sh)*q + (-phi'*Ch)*r
   + (q'*Ch+r'*(-Sh));
  psi'' = (phi'*Ch/Ct+phi'*Sh*Tt/Ct)*q
   + (-phi'*Sh/Ct+theta'*Ch*Tt/Ct)*r
   + (q'*Sh/Ct+r'*Ch/Ct);
end

class Main(simulator)
  private
    quad := create QuadCopter([0,0,0], 0, 0, 0);
    z := 0; zd := 0; e := 0; ei := 0; ei' := 0; u := 0; w := 0%s
  end
  simulator.timeStep := 0.0001;
  simulator.endTime := %g;
  z = dot(quad.P, [0,0,1]);
  zd = dot(quad.P', [0,0,1]);
  e = 1.5 - z;
  ei' = e;
  u = 4*e + 0.5*ei - 3*zd;
  if u > -quad.g
    w = sqrt(quad.m*(quad.g + u)/(4*quad.k))
  else
    w = 0.0
  end;
  quad.w1 = w; quad.w2 = w; quad.w3 = w; quad.w4 = w%s
end
)";

// `quadcopter_bench END 3d`: Main also draws the body, a box at P turned by the body angles.
static const char* k3DPrivate = "; _3D := []";
static const char* k3DBody =
    ";\n  _3D = [[\"Box\", quad.P, [0.16, 0.16, 0.05], [0.2, 0.2, 0.25],"
    " [quad.phi, -quad.theta, quad.psi]]]";
static bool k3D = false;

static double kEnd = 20.0;

struct Hand {
  // QuadCopter
  double g = 9.81, m = 0.468, l = 0.225, k = 2.98 * std::pow(10.0, -6.0),
         b = 1.140 * std::pow(10.0, -7.0);
  double IM = 3.357 * std::pow(10.0, -5.0), Ixx = 4.856 * std::pow(10.0, -3.0),
         Iyy = 4.856 * std::pow(10.0, -3.0);
  double Izz = 8.801 * std::pow(10.0, -3.0), Ax = 0.25, Ay = 0.25, Az = 0.25;
  double w1 = 0, w2 = 0, w3 = 0, w4 = 0, wT = 0, f1 = 0, f2 = 0, f3 = 0, f4 = 0, TM1 = 0, TM2 = 0,
         T = 0, TM3 = 0, TM4 = 0;
  double P[3] = {0, 0, 0}, Pd[3] = {0, 0, 0}, Pdd[3] = {0, 0, 0};
  double phi = 0, theta = 0, psi = 0, phid = 0, thetad = 0, psid = 0, phidd = 0, thetadd = 0,
         psidd = 0;
  double p = 0, q = 0, r = 0, pd = 0, qd = 0, rd = 0, Ch = 0, Sh = 0, Sp = 0, Cp = 0, St = 0,
         Ct = 0, Tt = 0;
  // Main
  double z = 0, zd = 0, e = 0, ei = 0, eid = 0, u = 0, w = 0;
  double box[6] = {0, 0, 0, 0, 0, 0};  // with 3d: the box's position and angles (Main's _3D)
  double time = 0;
};

static double dot3(const double* a, double b0, double b1, double b2) {
  double s = 0.0;
  s = s + a[0] * b0;
  s = s + a[1] * b1;
  s = s + a[2] * b2;
  return s;
}
static double sq(double x) {
  return std::pow(x, 2.0);
}
static void inc(double& x, double d, double h) {
  double p = d * h;
  x = x + p;
}

template <bool draw>
static Hand handLoop() {
  Hand s;
  const double h = 0.0001;
  while (!(s.time > kEnd)) {
    // Main's body (the parent first), then Main's integration.
    s.z = dot3(s.P, 0.0, 0.0, 1.0);
    s.zd = dot3(s.Pd, 0.0, 0.0, 1.0);
    s.e = 1.5 - s.z;
    s.eid = s.e;
    s.u = (4.0 * s.e + 0.5 * s.ei) - 3.0 * s.zd;
    if (s.u > -s.g)
      s.w = std::sqrt(s.m * (s.g + s.u) / (4.0 * s.k));
    else
      s.w = 0.0;
    s.w1 = s.w, s.w2 = s.w, s.w3 = s.w, s.w4 = s.w;
    if (draw) {
      s.box[0] = s.P[0], s.box[1] = s.P[1], s.box[2] = s.P[2];
      s.box[3] = s.phi, s.box[4] = -s.theta, s.box[5] = s.psi;
    }
    inc(s.ei, s.eid, h);
    // The QuadCopter's body.
    s.T = s.k * (((sq(s.w1) + sq(s.w2)) + sq(s.w3)) + sq(s.w4));
    s.f1 = s.k * sq(s.w1), s.TM1 = s.b * sq(s.w1);
    s.f2 = s.k * sq(s.w2), s.TM2 = s.b * sq(s.w2);
    s.f3 = s.k * sq(s.w3), s.TM3 = s.b * sq(s.w3);
    s.f4 = s.k * sq(s.w4), s.TM4 = s.b * sq(s.w4);
    s.wT = ((s.w1 - s.w2) + s.w3) - s.w4;
    s.Ch = std::cos(s.phi), s.Sh = std::sin(s.phi);
    s.Sp = std::sin(s.psi), s.Cp = std::cos(s.psi);
    s.St = std::sin(s.theta), s.Ct = std::cos(s.theta);
    s.Tt = std::tan(s.theta);
    double ng = -s.g, Tm = s.T / s.m, im = 1.0 / s.m;
    double a[3] = {ng * 0.0, ng * 0.0, ng * 1.0};
    double v[3] = {s.Cp * s.St * s.Ch + s.Sp * s.Sh, s.Sp * s.St * s.Ch - s.Cp * s.Sh, s.Ct * s.Ch};
    double dr[3] = {s.Ax * dot3(s.Pd, 1.0, 0.0, 0.0), s.Ay * dot3(s.Pd, 0.0, 1.0, 0.0),
                    s.Az * dot3(s.Pd, 0.0, 0.0, 1.0)};
    for (int i = 0; i < 3; ++i) s.Pdd[i] = (a[i] + Tm * v[i]) - im * dr[i];
    s.pd = ((s.Iyy - s.Izz) * s.q * s.r / s.Ixx - s.IM * s.q / s.Ixx * s.wT) +
           s.l * s.k * (sq(s.w4) - sq(s.w2)) / s.Ixx;
    s.qd = ((s.Izz - s.Ixx) * s.p * s.r / s.Iyy - s.IM * (-s.p) / s.Iyy * s.wT) +
           s.l * s.k * (sq(s.w3) - sq(s.w1)) / s.Iyy;
    s.rd = (s.Ixx - s.Iyy) * s.p * s.q / s.Izz +
           s.b * (((sq(s.w1) + sq(s.w2)) - sq(s.w3)) - sq(s.w4)) / s.Izz;
    s.phidd = ((s.phid * s.Ch * s.Tt + s.thetad * s.Sh / sq(s.Ct)) * s.q +
               ((-s.phid) * s.Sh * s.Ct + s.thetad * s.Ch / sq(s.Ct)) * s.r) +
              ((s.pd + s.qd * s.Sh * s.Tt) + s.rd * s.Ch * s.Tt);
    s.thetadd =
        (((-s.phid) * s.Sh) * s.q + ((-s.phid) * s.Ch) * s.r) + (s.qd * s.Ch + s.rd * (-s.Sh));
    s.psidd = ((s.phid * s.Ch / s.Ct + s.phid * s.Sh * s.Tt / s.Ct) * s.q +
               ((-s.phid) * s.Sh / s.Ct + s.thetad * s.Ch * s.Tt / s.Ct) * s.r) +
              (s.qd * s.Sh / s.Ct + s.rd * s.Ch / s.Ct);
    // Its appended integration, chains in declaration order: P, phi, theta, psi, p, q, r.
    for (int i = 0; i < 3; ++i) inc(s.Pd[i], s.Pdd[i], h);
    for (int i = 0; i < 3; ++i) inc(s.P[i], s.Pd[i], h);
    inc(s.phid, s.phidd, h), inc(s.phi, s.phid, h);
    inc(s.thetad, s.thetadd, h), inc(s.theta, s.thetad, h);
    inc(s.psid, s.psidd, h), inc(s.psi, s.psid, h);
    inc(s.p, s.pd, h), inc(s.q, s.qd, h), inc(s.r, s.rd, h);
    s.time = s.time + h;
  }
  return s;
}

int main(int argc, char** argv) {
  if (argc > 1) kEnd = std::atof(argv[1]);
  if (argc > 2) k3D = std::strcmp(argv[2], "3d") == 0;
  if (!(kEnd > 0)) {
    std::fprintf(stderr, "usage: quadcopter_bench [END_TIME [3d]]\n");
    return 2;
  }
  static char text[8192];
  std::snprintf(text, sizeof text, kModel, k3D ? k3DPrivate : "", kEnd, k3D ? k3DBody : "");
  SourceFile file("quadcopter_bench.acm", text);
  auto model = bench::compileModel(file);
  if (!model) return 1;
  Hand hand;
  bench::Times times;
  auto run = bench::runSideBySide([&] { hand = k3D ? handLoop<true>() : handLoop<false>(); },
                                  *model, times);
  if (!run) return 1;
  const sim::Simulation& simulation = *run;
  const Store& store = simulation.state().store();
  uint32_t quad = 2;  // #0.1
  const ClassInfo& qc = model->classes[static_cast<size_t>(store.objects[quad].cls)];
  auto f = [&](const char* name, int element = -1) {
    for (size_t k = 0; k < qc.fields.size(); ++k)
      if (qc.fields[k].str() == name) {
        const Value& v = store.slot(quad, static_cast<int32_t>(k));
        return element < 0 ? v.asDouble() : v.elems()[static_cast<size_t>(element)].asDouble();
      }
    return std::nan("");
  };
  int bad = 0;
  auto check = [&](const char* what, double engine, double handV) {
    if (!bench::same(engine, handV)) {
      ++bad;
      std::printf("  MISMATCH %s: engine %.17g, hand %.17g\n", what, engine, handV);
    }
  };
  for (int i = 0; i < 3; ++i) {
    check("P", f("P", i), hand.P[i]);
    check("P'", f("P'", i), hand.Pd[i]);
    check("P''", f("P''", i), hand.Pdd[i]);
  }
  check("phi", f("phi"), hand.phi);
  check("theta", f("theta"), hand.theta);
  check("psi", f("psi"), hand.psi);
  check("p", f("p"), hand.p);
  check("q", f("q"), hand.q);
  check("r", f("r"), hand.r);
  check("w1", f("w1"), hand.w1);
  check("T", f("T"), hand.T);
  check("time", simulation.time(), hand.time);
  if (k3D) {
    const ClassInfo& mc = model->classes[static_cast<size_t>(store.objects[0].cls)];
    for (size_t k = 0; k < mc.fields.size(); ++k) {
      if (mc.fields[k].str() != "_3D") continue;
      const Value& box = store.slot(0, static_cast<int32_t>(k)).elems()[0];
      for (int i = 0; i < 3; ++i) {
        check("_3D position", box.elems()[1].elems()[static_cast<size_t>(i)].asDouble(),
              hand.box[i]);
        check("_3D angle", box.elems()[4].elems()[static_cast<size_t>(i)].asDouble(),
              hand.box[3 + i]);
      }
    }
  }
  std::printf("quadcopter + PID hover%s: h = 1e-4, %g s (%.0f steps), final height %.6f\n",
              k3D ? " + _3D" : "", kEnd, kEnd / 1e-4, hand.P[2]);
  bench::printTimes(times);
  std::printf("  final states bit-identical: %s\n", bad == 0 ? "yes" : "NO");
  return bad == 0 ? 0 : 1;
}

// Assembly of eq 2.33 from a vehicle's parts.
#include <cmath>
#include <map>

#include "core/error.h"
#include "core/toml_reader.h"
#include "vehicle_response/vehicle.h"

namespace trackride::vehicle_response {

namespace {

struct Builder {
  const Vehicle& v;
  LinearSystem s;
  std::map<std::string, int> body_index, input_index;
  std::map<std::pair<int, DofKind>, int> dof_index;
  std::vector<int> centre_input;  // per body: the input its centre follows, or -1

  [[noreturn]] void Fail(int line, const std::string& field, const std::string& problem) const {
    throw InputError(InputLocation{.file = v.file, .line = line, .field = field}, problem);
  }

  int DofOf(int body, DofKind k) const {
    auto it = dof_index.find({body, k});
    return it == dof_index.end() ? -1 : it->second;
  }

  // Gradient over q and over u of a point's motion in `dir` (the kinematics in vehicle.h).
  struct Grad {
    Eigen::VectorXd q;
    Eigen::VectorXd u;
  };
  Grad PointGrad(const Endpoint& e, Direction dir, int line, const std::string& field) const {
    Grad g{Eigen::VectorXd::Zero(s.n()), Eigen::VectorXd::Zero(s.p())};
    if (e.target == "ground") return g;
    if (auto it = input_index.find(e.target); it != input_index.end()) {
      if (dir != Direction::kTranslational) {
        Fail(line, field, "a rotational element cannot end on an input (a wheel has no rotation)");
      }
      if (e.x_m != 0 || e.h_m != 0) Fail(line, field, "an offset on an input means nothing");
      g.u(it->second) = 1;
      return g;
    }
    auto bt = body_index.find(e.target);
    if (bt == body_index.end()) {
      std::string known;
      for (const auto& [n, i] : body_index) known += (known.empty() ? "" : ", ") + n;
      for (const auto& [n, i] : input_index) known += ", " + n;
      std::vector<std::string> all{"ground"};
      for (const auto& [n, i] : body_index) all.push_back(n);
      for (const auto& [n, i] : input_index) all.push_back(n);
      Fail(line, field,
           "\"" + e.target + "\" is no body or input of this vehicle" + DidYouMean(e.target, all) +
               "; expected one of " + known + ", ground");
    }
    const int b = bt->second;
    auto need = [&](DofKind k, const char* why) {
      const int d = DofOf(b, k);
      if (d < 0) {
        const std::string dof(kDofKindNames.Name(k));
        Fail(line, field,
             "body \"" + e.target + "\" has no " + dof + " degree of freedom (give it a " + dof +
                 " inertia) but " + why);
      }
      return d;
    };
    switch (dir) {
      case Direction::kTranslational:
        // The centre's translation: a DOF, or the input the centre follows.
        if (centre_input[b] >= 0) {
          g.u(centre_input[b]) = 1;
        } else {
          g.q(DofOf(b, v.plane == Plane::kVertical ? DofKind::kBounce : DofKind::kSway)) = 1;
        }
        if (v.plane == Plane::kVertical) {
          if (e.x_m != 0) g.q(need(DofKind::kPitch, "the point has an offset x_m")) = e.x_m;
          if (e.h_m != 0) Fail(line, field, "a height offset h_m has no effect in the vertical plane");
        } else {
          if (e.x_m != 0) g.q(need(DofKind::kYaw, "the point has an offset x_m")) = e.x_m;
          if (e.h_m != 0) g.q(need(DofKind::kRoll, "the point has a height h_m")) = e.h_m;
        }
        break;
      case Direction::kPitch: g.q(need(DofKind::kPitch, "the element acts in pitch")) = 1; break;
      case Direction::kYaw: g.q(need(DofKind::kYaw, "the element acts in yaw")) = 1; break;
      case Direction::kRoll: g.q(need(DofKind::kRoll, "the element acts in roll")) = 1; break;
    }
    return g;
  }

  // The inputs by name, with their distances along the vehicle.
  void IndexInputs() {
    for (std::size_t i = 0; i < v.inputs.size(); ++i) {
      input_index[v.inputs[i].name] = static_cast<int>(i);
      s.input_names.push_back(v.inputs[i].name);
      s.input_distance_m.push_back(v.inputs[i].distance_m);
    }
  }

  // A body's degrees of freedom: its centre's translation unless an input prescribes it, and
  // each rotation of the plane it has an inertia for.
  void AddBody(std::size_t b) {
    const Body& body = v.bodies[b];
    body_index[body.name] = static_cast<int>(b);
    centre_input.push_back(-1);
    if (!body.centre_input.empty()) {
      auto it = input_index.find(body.centre_input);
      if (it == input_index.end()) {
        Fail(body.line, "body " + body.name + ".centre_on_input",
             "\"" + body.centre_input + "\" is no input of this vehicle");
      }
      centre_input.back() = it->second;
    }
    auto add = [&](DofKind k, const char* unit) {
      dof_index[{static_cast<int>(b), k}] = static_cast<int>(s.dofs.size());
      s.dofs.push_back(
          Dof{body.name + "." + std::string(kDofKindNames.Name(k)), static_cast<int>(b), k, unit});
    };
    const bool translates = body.centre_input.empty();
    if (v.plane == Plane::kVertical) {
      if (translates) add(DofKind::kBounce, "m");
      if (body.pitch_inertia_kgm2 > 0) add(DofKind::kPitch, "rad");
    } else {
      if (translates) add(DofKind::kSway, "m");
      if (body.yaw_inertia_kgm2 > 0) add(DofKind::kYaw, "rad");
      if (body.roll_inertia_kgm2 > 0) add(DofKind::kRoll, "rad");
    }
  }

  // The matrices at zero, sized to the DOFs and inputs, with each DOF's mass or inertia.
  void StartMatrices() {
    const int n = s.n(), p = s.p();
    s.M = Eigen::MatrixXd::Zero(n, n);
    s.L0 = Eigen::MatrixXd::Zero(n, n);
    s.L1 = Eigen::MatrixXd::Zero(n, n);
    s.K = Eigen::MatrixXd::Zero(n, n);
    s.E = Eigen::MatrixXd::Zero(n, p);
    s.C = Eigen::MatrixXd::Zero(n, p);
    s.D = Eigen::MatrixXd::Zero(n, p);
    for (const Dof& d : s.dofs) {
      const Body& body = v.bodies[d.body];
      const int i = static_cast<int>(&d - s.dofs.data());
      switch (d.kind) {
        case DofKind::kBounce:
        case DofKind::kSway: s.M(i, i) = body.mass_kg; break;
        case DofKind::kPitch: s.M(i, i) = body.pitch_inertia_kgm2; break;
        case DofKind::kYaw: s.M(i, i) = body.yaw_inertia_kgm2; break;
        case DofKind::kRoll: s.M(i, i) = body.roll_inertia_kgm2; break;
      }
    }
  }

  // Springs, dampers, inertances: deflection delta = gq.q + gu.u with gq = g_from.q - g_to.q,
  // gu = g_from.u - g_to.u; potential k delta^2 / 2 gives K += k gq gq^T and D -= k gq gu^T,
  // dissipation c delta'^2 / 2 gives L and C, kinetic energy b delta'^2 / 2 gives M and E.
  void AddElement(const Element& e) {
    const std::string f = "element " + e.name;
    if (e.from.target == e.to.target) Fail(e.line, f, "both ends are on \"" + e.from.target + "\"");
    const Grad a = PointGrad(e.from, e.direction, e.line, f + ".from");
    const Grad b = PointGrad(e.to, e.direction, e.line, f + ".to");
    const Eigen::VectorXd gq = a.q - b.q;
    const Eigen::VectorXd gu = a.u - b.u;
    if (gq.cwiseAbs().maxCoeff() == 0) {
      Fail(e.line, f,
           "neither end moves with a degree of freedom (an element between inputs, ground or "
           "body centres that follow inputs moves nothing)");
    }
    s.M += e.inertance * gq * gq.transpose();
    s.E -= e.inertance * gq * gu.transpose();
    double k = e.stiffness;
    // Track resilience in series with a spring on a wheel input (thesis §6.2.1, §7.2.1).
    for (int j = 0; j < s.p(); ++j) {
      const double kt = v.inputs[j].track_stiffness_n_per_m;
      if (gu(j) != 0 && kt > 0 && k > 0) k = k * kt / (k + kt);
    }
    s.K += k * gq * gq.transpose();
    s.D -= k * gq * gu.transpose();
    s.L0 += e.damping * gq * gq.transpose();
    s.C -= e.damping * gq * gu.transpose();
  }

  // Wheelsets (eq 5.1-5.2 with erratum 3; eq 2.24-2.25): with y_w the wheelset's sway and
  // psi its yaw, lateral force F = -(2 f22/V) y_w' + 2 f22 psi - K_gt (y_w - y_a), yaw couple
  // G = -(2 f11 a^2/V) psi' - (2 f11 a lambda0/r0)(y_w - y_a). Generalised forces: g_y F + g_psi G.
  void AddWheelset(const Wheelset& w) {
    const std::string f = "wheelset " + w.name;
    auto bt = body_index.find(w.body);
    if (bt == body_index.end())
      Fail(w.line, f + ".body", "\"" + w.body + "\" is no body of this vehicle");
    if (centre_input[bt->second] >= 0) {
      Fail(w.line, f + ".body",
           "body \"" + w.body +
               "\" follows an input (centre_on_input); a wheelset needs a body with sway");
    }
    auto it = input_index.find(w.input);
    if (it == input_index.end())
      Fail(w.line, f + ".input", "\"" + w.input + "\" is no input of this vehicle");
    const Grad gy = PointGrad(Endpoint{w.body, w.x_m, 0}, Direction::kTranslational, w.line, f);
    Eigen::VectorXd gpsi = Eigen::VectorXd::Zero(s.n());
    const int yaw = DofOf(bt->second, DofKind::kYaw);
    if (yaw < 0)
      Fail(w.line, f + ".body", "body \"" + w.body + "\" needs a yaw inertia to carry a wheelset");
    gpsi(yaw) = 1;
    const double a = w.semi_gauge_m;
    const double steer = 2 * w.f11_n * a * w.conicity / w.rolling_radius_m;
    s.L1 += 2 * w.f22_n * gy.q * gy.q.transpose() + 2 * w.f11_n * a * a * gpsi * gpsi.transpose();
    s.K += w.kg_tread_n_per_m * gy.q * gy.q.transpose() - 2 * w.f22_n * gy.q * gpsi.transpose() +
           steer * gpsi * gy.q.transpose();
    s.D.col(it->second) += w.kg_tread_n_per_m * gy.q + steer * gpsi;
    if (w.kg_flange_n_per_m > 0) {
      s.flanges.push_back(FlangeContact{w.name, gy.q, it->second, w.kg_tread_n_per_m,
                                        w.kg_flange_n_per_m, w.flange_clearance_m});
    }
  }

  // An output's row: the motion of an input, or of a point of a body in its direction.
  OutputRow OutputRowOf(const OutputPoint& o) const {
    const std::string f = "output " + o.name;
    OutputRow row;
    row.name = o.name;
    row.force_mass_kg = o.force_mass_kg;
    row.wheel_load_n = o.wheel_load_n;
    row.q = Eigen::RowVectorXd::Zero(s.n());
    row.u = Eigen::RowVectorXd::Zero(s.p());
    const bool rotation = o.direction == OutputDirection::kPitch ||
                          o.direction == OutputDirection::kYaw ||
                          o.direction == OutputDirection::kRoll;
    row.unit = rotation ? "rad" : "m";
    if (!o.input.empty()) {
      auto it = input_index.find(o.input);
      if (it == input_index.end())
        Fail(o.line, f + ".input", "\"" + o.input + "\" is no input of this vehicle");
      if (rotation) Fail(o.line, f + ".direction", "an input has no rotation");
      row.u(it->second) = 1;
      return row;
    }
    if (!body_index.count(o.body)) {
      Fail(o.line, f + ".body",
           "\"" + o.body + "\" is no body of this vehicle (an output on no body)");
    }
    const Direction d = o.direction == OutputDirection::kPitch  ? Direction::kPitch
                        : o.direction == OutputDirection::kYaw  ? Direction::kYaw
                        : o.direction == OutputDirection::kRoll ? Direction::kRoll
                                                                : Direction::kTranslational;
    const Grad g = PointGrad(Endpoint{o.body, o.x_m, o.h_m}, d, o.line, f);
    row.q = g.q.transpose();
    row.u = g.u.transpose();
    return row;
  }

  // A DOF that nothing holds (no stiffness on its diagonal and no creep) makes A(0) singular:
  // the body floats. Reject it by name rather than print infinite responses.
  void RejectFloatingDofs() const {
    for (int i = 0; i < s.n(); ++i) {
      if (s.K(i, i) <= 0 && s.L1(i, i) <= 0) {
        Fail(v.bodies[s.dofs[i].body].line, "body " + v.bodies[s.dofs[i].body].name,
             "degree of freedom " + s.dofs[i].name + " is held by no spring: the system is singular");
      }
    }
  }

  void Build() {
    s.vehicle = v.name;
    s.plane = v.plane;
    if (v.bodies.empty()) Fail(0, "body", "a vehicle needs at least one body");
    IndexInputs();
    for (std::size_t b = 0; b < v.bodies.size(); ++b) AddBody(b);
    StartMatrices();
    for (const Element& e : v.elements) AddElement(e);
    for (const Wheelset& w : v.wheelsets) AddWheelset(w);
    for (const OutputPoint& o : v.outputs) s.outputs.push_back(OutputRowOf(o));
    RejectFloatingDofs();
  }
};

}  // namespace

LinearSystem Assemble(const Vehicle& v) {
  Builder b{v, {}, {}, {}, {}, {}};
  b.Build();
  return std::move(b.s);
}

}  // namespace trackride::vehicle_response

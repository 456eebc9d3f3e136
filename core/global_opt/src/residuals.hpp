// The Ceres cost functors of the global optimisation (private to this library). Poses are two
// parameter blocks each: an Eigen quaternion (x, y, z, w; EigenQuaternionManifold) and a
// translation, T_map_submap = (q, t).
#pragma once

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "armap/global_opt/edges.hpp"

namespace armap::global_opt::detail {

// E_pose (eq. 5): the error E = M^-1 * (T_a^-1 T_b) of the estimated relative pose against the
// measured one M, as (2 vec(q_E), t_E) (edges.hpp's order), whitened by sqrt(information).
struct PoseEdgeResidual {
  PoseEdgeResidual(const Pose3d& measured, const Matrix6d& sqrt_information)
      : q_inv(measured.rotation().conjugate()), t(measured.translation()), L(sqrt_information) {}

  template <class T>
  bool operator()(const T* qa_, const T* ta_, const T* qb_, const T* tb_, T* r_) const {
    Eigen::Map<const Eigen::Quaternion<T>> qa(qa_), qb(qb_);
    Eigen::Map<const Eigen::Matrix<T, 3, 1>> ta(ta_), tb(tb_);
    const Eigen::Quaternion<T> qa_inv = qa.conjugate();
    const Eigen::Quaternion<T> q_ab = qa_inv * qb;
    const Eigen::Matrix<T, 3, 1> t_ab = qa_inv * (tb - ta);
    const Eigen::Quaternion<T> m_inv = q_inv.cast<T>();
    const Eigen::Quaternion<T> qe = m_inv * q_ab;
    const Eigen::Matrix<T, 3, 1> te = m_inv * (t_ab - t.cast<T>());
    Eigen::Matrix<T, 6, 1> e;
    // The sign makes the rotation part the same 2 vec(q) for q and -q.
    const T s = qe.w() < T(0) ? T(-2) : T(2);
    e << s * qe.x(), s * qe.y(), s * qe.z(), te;
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(r_);
    r = L.cast<T>() * e;
    return true;
  }

  Eigen::Quaterniond q_inv;
  Eigen::Vector3d t;
  Matrix6d L;
};

// E_loop (eq. 6): a source point p of submap b against a plane (n, c) of submap a, (n . (T_a^-1 T_b p - c)) / sigma.
struct PlaneResidual {
  PlaneResidual(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, const Eigen::Vector3d& c, double sigma)
      : p(point), n(normal), d(normal.dot(c)), inv_sigma(1.0 / sigma) {}

  template <class T>
  bool operator()(const T* qa_, const T* ta_, const T* qb_, const T* tb_, T* r) const {
    Eigen::Map<const Eigen::Quaternion<T>> qa(qa_), qb(qb_);
    Eigen::Map<const Eigen::Matrix<T, 3, 1>> ta(ta_), tb(tb_);
    const Eigen::Matrix<T, 3, 1> in_a = qa.conjugate() * (qb * p.cast<T>() + tb - ta);
    r[0] = (n.cast<T>().dot(in_a) - T(d)) * T(inv_sigma);
    return true;
  }

  Eigen::Vector3d p, n;
  double d, inv_sigma;
};

// A tilted-lidar point through the mount's delta: p = V * delta * q with V = T_submap_lidar of the
// sweep it was seen from (the mount used) and q = V^-1 p_submap (the point in that lidar's frame).
template <class T>
Eigen::Matrix<T, 3, 1> corrected_point(const Pose3d& V, const Eigen::Vector3d& q, const T* qd_, const T* td_) {
  Eigen::Map<const Eigen::Quaternion<T>> qd(qd_);
  Eigen::Map<const Eigen::Matrix<T, 3, 1>> td(td_);
  const Eigen::Matrix<T, 3, 1> in_lidar = qd * q.cast<T>() + td;
  return V.rotation().cast<T>() * in_lidar + V.translation().cast<T>();
}

// The same as PlaneResidual for a tilted-lidar point of b, corrected by the mount's delta.
struct MountPlaneResidual {
  MountPlaneResidual(const Pose3d& viewpoint, const Eigen::Vector3d& in_lidar, const Eigen::Vector3d& normal,
                     const Eigen::Vector3d& c, double sigma)
      : V(viewpoint), q(in_lidar), n(normal), d(normal.dot(c)), inv_sigma(1.0 / sigma) {}

  template <class T>
  bool operator()(const T* qa_, const T* ta_, const T* qb_, const T* tb_, const T* qd, const T* td, T* r) const {
    Eigen::Map<const Eigen::Quaternion<T>> qa(qa_), qb(qb_);
    Eigen::Map<const Eigen::Matrix<T, 3, 1>> ta(ta_), tb(tb_);
    const Eigen::Matrix<T, 3, 1> p = corrected_point(V, q, qd, td);
    const Eigen::Matrix<T, 3, 1> in_a = qa.conjugate() * (qb * p + tb - ta);
    r[0] = (n.cast<T>().dot(in_a) - T(d)) * T(inv_sigma);
    return true;
  }

  Pose3d V;
  Eigen::Vector3d q, n;
  double d, inv_sigma;
};

// A tilted-lidar point against a reference-lidar plane of its own submap: the submap's pose drops
// out, only the mount's delta moves it.
struct MountOnlyPlaneResidual {
  MountOnlyPlaneResidual(const Pose3d& viewpoint, const Eigen::Vector3d& in_lidar, const Eigen::Vector3d& normal,
                         const Eigen::Vector3d& c, double sigma)
      : V(viewpoint), q(in_lidar), n(normal), d(normal.dot(c)), inv_sigma(1.0 / sigma) {}

  template <class T>
  bool operator()(const T* qd, const T* td, T* r) const {
    r[0] = (n.cast<T>().dot(corrected_point(V, q, qd, td)) - T(d)) * T(inv_sigma);
    return true;
  }

  Pose3d V;
  Eigen::Vector3d q, n;
  double d, inv_sigma;
};

}  // namespace armap::global_opt::detail

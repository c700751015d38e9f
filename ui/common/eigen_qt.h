#pragma once
// Conversions at the edge between core (Eigen, std::filesystem) and Qt types.

#include <Eigen/Core>
#include <QMatrix4x4>
#include <QPointF>
#include <QString>
#include <QVector2D>
#include <QVector3D>
#include <filesystem>

namespace posemls::ui {

inline QVector3D toQt(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }
inline QVector2D toQt(const Eigen::Vector2f& v) { return {v.x(), v.y()}; }

/// QMatrix4x4's pointer constructor reads row-major values; Eigen stores column-major.
inline QMatrix4x4 toQt(const Eigen::Matrix4f& m) {
  const Eigen::Matrix<float, 4, 4, Eigen::RowMajor> rowMajor = m;
  return QMatrix4x4(rowMajor.data());
}

inline Eigen::Vector3f toEigen(const QVector3D& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Vector2f toEigen(const QPointF& p) { return {float(p.x()), float(p.y())}; }

/// Paths go through UTF-16 so non-ASCII file names survive on every platform.
inline QString toQString(const std::filesystem::path& path) { return QString::fromStdU16String(path.u16string()); }
inline std::filesystem::path toPath(const QString& path) { return std::filesystem::path(path.toStdU16String()); }

}  // namespace posemls::ui

#pragma once
// Private RAII owners of CHOLMOD objects (never included by public headers). Every object is
// freed with the cholmod_common that allocated it, so a Common must outlive its objects:
// declare it first in any class that holds both.

#include <cholmod.h>

#include <memory>

namespace lcl::backend::internal {

/// A cholmod_common set up for lcl: supernodal factorization, no printing, no error handler.
class CholmodCommon {
 public:
  CholmodCommon() {
    cholmod_start(&common_);
    common_.print = 0;
    common_.error_handler = nullptr;
    common_.supernodal = CHOLMOD_SUPERNODAL;
    // Try both AMD and METIS and keep the ordering with less fill: on mesh-like pose graphs
    // (torus3D) METIS saves ~17 % of the factorization flops, and CHOLMOD's default only tries
    // METIS when AMD's fill is far worse. The analysis runs once per solve.
    common_.nmethods = 2;
    common_.method[0].ordering = CHOLMOD_AMD;
    common_.method[1].ordering = CHOLMOD_METIS;
  }
  ~CholmodCommon() { cholmod_finish(&common_); }
  CholmodCommon(const CholmodCommon&) = delete;
  CholmodCommon& operator=(const CholmodCommon&) = delete;

  cholmod_common* get() { return &common_; }

 private:
  cholmod_common common_{};
};

/// Frees a CHOLMOD object through the common that made it.
template <class T>
struct CholmodDeleter {
  cholmod_common* common = nullptr;
  void operator()(T* object) const;
};

template <>
inline void CholmodDeleter<cholmod_sparse>::operator()(cholmod_sparse* object) const {
  cholmod_free_sparse(&object, common);
}
template <>
inline void CholmodDeleter<cholmod_factor>::operator()(cholmod_factor* object) const {
  cholmod_free_factor(&object, common);
}
template <>
inline void CholmodDeleter<cholmod_dense>::operator()(cholmod_dense* object) const {
  cholmod_free_dense(&object, common);
}

using CholmodSparse = std::unique_ptr<cholmod_sparse, CholmodDeleter<cholmod_sparse>>;
using CholmodFactor = std::unique_ptr<cholmod_factor, CholmodDeleter<cholmod_factor>>;
using CholmodDense = std::unique_ptr<cholmod_dense, CholmodDeleter<cholmod_dense>>;

}  // namespace lcl::backend::internal

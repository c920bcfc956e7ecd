// far/stencilTable.h: OsdManifold::Far stencils and stencil tables, as in OpenSubdiv's
// far/stencilTable.h (StencilReal / Stencil, StencilTableReal / StencilTable,
// LimitStencilReal / LimitStencil, LimitStencilTableReal / LimitStencilTable; one
// header, as OpenSubdiv has it). A table is flat: sizes, offsets, control indices
// and weights; UpdateValues applies it to any primvar type with Clear() and
// AddWithWeight(src, weight), like OpenSubdiv.
//
// In osd_manifold, the patch table's local point stencils map base vertices to the
// spline's control points, and limit stencils map base vertices to surface points
// (a frame is one sparse product). Float tables are real StencilTable /
// LimitStencilTable objects, so OpenSubdiv's downcasts are valid here. Empty tables
// are handled (UpdateValues does nothing).
#ifndef OSD_MANIFOLD_FAR_STENCIL_TABLE_H
#define OSD_MANIFOLD_FAR_STENCIL_TABLE_H

#include "osd_manifold/far/types.h"

#include <cassert>
#include <vector>

namespace OsdManifold {
namespace Far {

class PatchTableFactory;
template <typename REAL>
class StencilTableFactoryReal;
template <typename REAL>
class LimitStencilTableFactoryReal;

template <typename REAL>
class StencilReal {
public:
    StencilReal() : _size(0), _indices(0), _weights(0) {}
    StencilReal(int *size, Index *indices, REAL *weights) : _size(size), _indices(indices), _weights(weights) {}
    StencilReal(StencilReal const &other) = default;
    StencilReal &operator=(StencilReal const &other) = default;

    int GetSize() const { return *_size; }
    int *GetSizePtr() const { return _size; }
    Index const *GetVertexIndices() const { return _indices; }
    REAL const *GetWeights() const { return _weights; }
    void Next() {
        int stride = *_size;
        ++_size;
        _indices += stride;
        _weights += stride;
    }

protected:
    friend class StencilTableFactoryReal<REAL>;
    friend class LimitStencilTableFactoryReal<REAL>;
    int *_size;
    Index *_indices;
    REAL *_weights;
};

class Stencil : public StencilReal<float> {
protected:
    typedef StencilReal<float> BaseStencil;

public:
    Stencil() : BaseStencil() {}
    Stencil(BaseStencil const &other) : BaseStencil(other) {}
    Stencil(int *size, Index *indices, float *weights) : BaseStencil(size, indices, weights) {}
};

template <typename REAL>
class StencilTableReal {
protected:
    StencilTableReal(int numControlVerts, std::vector<int> sizes, std::vector<Index> indices, std::vector<REAL> weights)
        : _numControlVertices(numControlVerts), _sizes(std::move(sizes)), _indices(std::move(indices)),
          _weights(std::move(weights)) {
        generateOffsets();
    }

public:
    virtual ~StencilTableReal() {}

    int GetNumStencils() const { return (int)_sizes.size(); }
    int GetNumControlVertices() const { return _numControlVertices; }
    StencilReal<REAL> GetStencil(Index i) const {
        return StencilReal<REAL>(const_cast<int *>(&_sizes[(size_t)i]),
                                 const_cast<Index *>(_indices.data() + _offsets[(size_t)i]),
                                 const_cast<REAL *>(_weights.data() + _offsets[(size_t)i]));
    }
    std::vector<int> const &GetSizes() const { return _sizes; }
    std::vector<Index> const &GetOffsets() const { return _offsets; }
    std::vector<Index> const &GetControlIndices() const { return _indices; }
    std::vector<REAL> const &GetWeights() const { return _weights; }
    StencilReal<REAL> operator[](Index index) const { return GetStencil(index); }

    template <class T, class U>
    void UpdateValues(T const &srcValues, U &dstValues, Index start = -1, Index end = -1) const {
        this->update(srcValues, dstValues, _weights, start, end);
    }
    template <class T1, class T2, class U>
    void UpdateValues(T1 const &srcBase, int numBase, T2 const &srcRef, U &dstValues, Index start = -1,
                      Index end = -1) const {
        this->update(srcBase, numBase, srcRef, dstValues, _weights, start, end);
    }
    template <class T, class U>
    void UpdateValues(T const *src, U *dst, Index start = -1, Index end = -1) const {
        this->update(src, dst, _weights, start, end);
    }
    template <class T1, class T2, class U>
    void UpdateValues(T1 const *srcBase, int numBase, T2 const *srcRef, U *dst, Index start = -1,
                      Index end = -1) const {
        this->update(srcBase, numBase, srcRef, dst, _weights, start, end);
    }

    void Clear() {
        _numControlVertices = 0;
        _sizes.clear();
        _offsets.clear();
        _indices.clear();
        _weights.clear();
    }

protected:
    template <class T, class U>
    void update(T const &srcValues, U &dstValues, std::vector<REAL> const &valueWeights, Index start,
                Index end) const {
        if (_sizes.empty()) return;
        if (start < 0) start = 0;
        int last = (end < start) ? GetNumStencils() : end;
        for (int i = start; i < last; ++i) {
            dstValues[i].Clear();
            int o = _offsets[(size_t)i];
            for (int j = 0; j < _sizes[(size_t)i]; ++j)
                dstValues[i].AddWithWeight(srcValues[_indices[(size_t)(o + j)]], valueWeights[(size_t)(o + j)]);
        }
    }
    template <class T1, class T2, class U>
    void update(T1 const &srcBase, int numBase, T2 const &srcRef, U &dstValues, std::vector<REAL> const &valueWeights,
                Index start, Index end) const {
        if (_sizes.empty()) return;
        if (start < 0) start = 0;
        int last = (end < start) ? GetNumStencils() : end;
        for (int i = start; i < last; ++i) {
            dstValues[i].Clear();
            int o = _offsets[(size_t)i];
            for (int j = 0; j < _sizes[(size_t)i]; ++j) {
                Index k = _indices[(size_t)(o + j)];
                if (k < numBase)
                    dstValues[i].AddWithWeight(srcBase[k], valueWeights[(size_t)(o + j)]);
                else
                    dstValues[i].AddWithWeight(srcRef[k - numBase], valueWeights[(size_t)(o + j)]);
            }
        }
    }
    void generateOffsets() {
        _offsets.resize(_sizes.size());
        Index offset = 0;
        for (size_t i = 0; i < _sizes.size(); ++i) {
            _offsets[i] = offset;
            offset += _sizes[i];
        }
    }

    StencilTableReal() : _numControlVertices(0) {}
    explicit StencilTableReal(int numControlVerts) : _numControlVertices(numControlVerts) {}

    friend class StencilTableFactoryReal<REAL>;
    friend class LimitStencilTableFactoryReal<REAL>;
    friend class Far::PatchTableFactory;

    int _numControlVertices;
    std::vector<int> _sizes;
    std::vector<Index> _offsets, _indices;
    std::vector<REAL> _weights;
};

class StencilTable : public StencilTableReal<float> {
protected:
    typedef StencilTableReal<float> BaseTable;

public:
    Stencil GetStencil(Index index) const { return Stencil(BaseTable::GetStencil(index)); }
    Stencil operator[](Index index) const { return Stencil(BaseTable::GetStencil(index)); }

protected:
    friend class StencilTableFactoryReal<float>;
    friend class Far::PatchTableFactory;
    StencilTable() : BaseTable() {}
    explicit StencilTable(int numControlVerts) : BaseTable(numControlVerts) {}
    StencilTable(int numControlVerts, std::vector<int> sizes, std::vector<Index> indices, std::vector<float> weights)
        : BaseTable(numControlVerts, std::move(sizes), std::move(indices), std::move(weights)) {}
};

template <typename REAL>
class LimitStencilReal : public StencilReal<REAL> {
public:
    LimitStencilReal(int *size, Index *indices, REAL *weights, REAL *duWeights = 0, REAL *dvWeights = 0,
                     REAL *duuWeights = 0, REAL *duvWeights = 0, REAL *dvvWeights = 0)
        : StencilReal<REAL>(size, indices, weights), _duWeights(duWeights), _dvWeights(dvWeights),
          _duuWeights(duuWeights), _duvWeights(duvWeights), _dvvWeights(dvvWeights) {}

    REAL const *GetDuWeights() const { return _duWeights; }
    REAL const *GetDvWeights() const { return _dvWeights; }
    REAL const *GetDuuWeights() const { return _duuWeights; }
    REAL const *GetDuvWeights() const { return _duvWeights; }
    REAL const *GetDvvWeights() const { return _dvvWeights; }

    void Next() {
        int stride = *this->_size;
        ++this->_size;
        this->_indices += stride;
        this->_weights += stride;
        if (_duWeights) _duWeights += stride;
        if (_dvWeights) _dvWeights += stride;
        if (_duuWeights) _duuWeights += stride;
        if (_duvWeights) _duvWeights += stride;
        if (_dvvWeights) _dvvWeights += stride;
    }

private:
    friend class StencilTableFactoryReal<REAL>;
    friend class LimitStencilTableFactoryReal<REAL>;
    REAL *_duWeights, *_dvWeights, *_duuWeights, *_duvWeights, *_dvvWeights;
};

class LimitStencil : public LimitStencilReal<float> {
protected:
    typedef LimitStencilReal<float> BaseStencil;

public:
    LimitStencil(BaseStencil const &other) : BaseStencil(other) {}
    LimitStencil(int *size, Index *indices, float *weights, float *duWeights = 0, float *dvWeights = 0,
                 float *duuWeights = 0, float *duvWeights = 0, float *dvvWeights = 0)
        : BaseStencil(size, indices, weights, duWeights, dvWeights, duuWeights, duvWeights, dvvWeights) {}
};

template <typename REAL>
class LimitStencilTableReal : public StencilTableReal<REAL> {
protected:
    LimitStencilTableReal(int numControlVerts, std::vector<int> sizes, std::vector<Index> indices,
                          std::vector<REAL> weights, std::vector<REAL> duWeights, std::vector<REAL> dvWeights,
                          std::vector<REAL> duuWeights, std::vector<REAL> duvWeights, std::vector<REAL> dvvWeights)
        : StencilTableReal<REAL>(numControlVerts, std::move(sizes), std::move(indices), std::move(weights)),
          _duWeights(std::move(duWeights)), _dvWeights(std::move(dvWeights)), _duuWeights(std::move(duuWeights)),
          _duvWeights(std::move(duvWeights)), _dvvWeights(std::move(dvvWeights)) {}

public:
    LimitStencilReal<REAL> GetLimitStencil(Index i) const {
        size_t o = (size_t)this->_offsets[(size_t)i];
        auto at = [o](std::vector<REAL> const &v) { return v.empty() ? (REAL *)0 : const_cast<REAL *>(v.data() + o); };
        return LimitStencilReal<REAL>(const_cast<int *>(&this->_sizes[(size_t)i]),
                                      const_cast<Index *>(this->_indices.data() + o),
                                      const_cast<REAL *>(this->_weights.data() + o), at(_duWeights), at(_dvWeights),
                                      at(_duuWeights), at(_duvWeights), at(_dvvWeights));
    }
    LimitStencilReal<REAL> operator[](Index index) const { return GetLimitStencil(index); }

    std::vector<REAL> const &GetDuWeights() const { return _duWeights; }
    std::vector<REAL> const &GetDvWeights() const { return _dvWeights; }
    std::vector<REAL> const &GetDuuWeights() const { return _duuWeights; }
    std::vector<REAL> const &GetDuvWeights() const { return _duvWeights; }
    std::vector<REAL> const &GetDvvWeights() const { return _dvvWeights; }

    // Derivative updates do nothing when the table was built without those weights.
    template <class T, class U>
    void UpdateDerivs(T const &srcValues, U &uderivs, U &vderivs, int start = -1, int end = -1) const {
        upd(srcValues, uderivs, _duWeights, start, end);
        upd(srcValues, vderivs, _dvWeights, start, end);
    }
    template <class T1, class T2, class U>
    void UpdateDerivs(T1 const &srcBase, int numBase, T2 const &srcRef, U &uderivs, U &vderivs, int start = -1,
                      int end = -1) const {
        upd(srcBase, numBase, srcRef, uderivs, _duWeights, start, end);
        upd(srcBase, numBase, srcRef, vderivs, _dvWeights, start, end);
    }
    template <class T, class U>
    void UpdateDerivs(T const *src, U *uderivs, U *vderivs, int start = -1, int end = -1) const {
        upd(src, uderivs, _duWeights, start, end);
        upd(src, vderivs, _dvWeights, start, end);
    }
    template <class T1, class T2, class U>
    void UpdateDerivs(T1 const *srcBase, int numBase, T2 const *srcRef, U *uderivs, U *vderivs, int start = -1,
                      int end = -1) const {
        upd(srcBase, numBase, srcRef, uderivs, _duWeights, start, end);
        upd(srcBase, numBase, srcRef, vderivs, _dvWeights, start, end);
    }
    template <class T, class U>
    void Update2ndDerivs(T const &srcValues, U &uuderivs, U &uvderivs, U &vvderivs, int start = -1,
                         int end = -1) const {
        upd(srcValues, uuderivs, _duuWeights, start, end);
        upd(srcValues, uvderivs, _duvWeights, start, end);
        upd(srcValues, vvderivs, _dvvWeights, start, end);
    }
    template <class T1, class T2, class U>
    void Update2ndDerivs(T1 const &srcBase, int numBase, T2 const &srcRef, U &uuderivs, U &uvderivs, U &vvderivs,
                         int start = -1, int end = -1) const {
        upd(srcBase, numBase, srcRef, uuderivs, _duuWeights, start, end);
        upd(srcBase, numBase, srcRef, uvderivs, _duvWeights, start, end);
        upd(srcBase, numBase, srcRef, vvderivs, _dvvWeights, start, end);
    }
    template <class T, class U>
    void Update2ndDerivs(T const *src, U *uuderivs, U *uvderivs, U *vvderivs, int start = -1, int end = -1) const {
        upd(src, uuderivs, _duuWeights, start, end);
        upd(src, uvderivs, _duvWeights, start, end);
        upd(src, vvderivs, _dvvWeights, start, end);
    }
    template <class T1, class T2, class U>
    void Update2ndDerivs(T1 const *srcBase, int numBase, T2 const *srcRef, U *uuderivs, U *uvderivs, U *vvderivs,
                         int start = -1, int end = -1) const {
        upd(srcBase, numBase, srcRef, uuderivs, _duuWeights, start, end);
        upd(srcBase, numBase, srcRef, uvderivs, _duvWeights, start, end);
        upd(srcBase, numBase, srcRef, vvderivs, _dvvWeights, start, end);
    }

    void Clear() {
        StencilTableReal<REAL>::Clear();
        _duWeights.clear();
        _dvWeights.clear();
        _duuWeights.clear();
        _duvWeights.clear();
        _dvvWeights.clear();
    }

private:
    template <class T, class U>
    void upd(T const &s, U &d, std::vector<REAL> const &w, int start, int end) const {
        if (!w.empty()) this->update(s, d, w, start, end);
    }
    template <class T1, class T2, class U>
    void upd(T1 const &sb, int nb, T2 const &sr, U &d, std::vector<REAL> const &w, int start, int end) const {
        if (!w.empty()) this->update(sb, nb, sr, d, w, start, end);
    }

    friend class LimitStencilTableFactoryReal<REAL>;
    std::vector<REAL> _duWeights, _dvWeights, _duuWeights, _duvWeights, _dvvWeights;
};

class LimitStencilTable : public LimitStencilTableReal<float> {
protected:
    typedef LimitStencilTableReal<float> BaseTable;

public:
    LimitStencil GetLimitStencil(Index index) const { return LimitStencil(BaseTable::GetLimitStencil(index)); }
    LimitStencil operator[](Index index) const { return LimitStencil(BaseTable::GetLimitStencil(index)); }

protected:
    friend class LimitStencilTableFactoryReal<float>;
    LimitStencilTable(int numControlVerts, std::vector<int> sizes, std::vector<Index> indices,
                      std::vector<float> weights, std::vector<float> duWeights, std::vector<float> dvWeights,
                      std::vector<float> duuWeights, std::vector<float> duvWeights, std::vector<float> dvvWeights)
        : BaseTable(numControlVerts, std::move(sizes), std::move(indices), std::move(weights), std::move(duWeights),
                    std::move(dvWeights), std::move(duuWeights), std::move(duvWeights), std::move(dvvWeights)) {}
};

} // namespace Far
} // namespace OsdManifold
#endif

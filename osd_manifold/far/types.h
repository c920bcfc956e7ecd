// far/types.h: index types and the light array views (Vtr::ConstArray / Vtr::Array)
// that OpenSubdiv's Far interfaces return, with the same names and members.
#ifndef OSD_MANIFOLD_FAR_TYPES_H
#define OSD_MANIFOLD_FAR_TYPES_H

#include <vector>

namespace OsdManifold {
namespace Vtr {

typedef int Index;
static const Index INDEX_INVALID = -1;
inline bool IndexIsValid(Index index) { return index != INDEX_INVALID; }
typedef unsigned short LocalIndex;
static const int VALENCE_LIMIT = ((1 << 16) - 1);

template <typename TYPE>
class ConstArray {
public:
    typedef TYPE value_type;
    typedef int size_type;
    typedef TYPE const &const_reference;
    typedef TYPE const *const_iterator;
    typedef TYPE &reference;
    typedef TYPE *iterator;

    ConstArray() : _begin(0), _size(0) {}
    ConstArray(value_type const *ptr, size_type sizeArg) : _begin(ptr), _size(sizeArg) {}
    size_type size() const { return _size; }
    bool empty() const { return _size == 0; }
    const_reference operator[](int index) const { return _begin[index]; }
    const_iterator begin() const { return _begin; }
    const_iterator end() const { return _begin + _size; }
    size_type FindIndex(value_type value) const {
        for (size_type i = 0; i < _size; ++i)
            if (value == _begin[i]) return i;
        return -1;
    }

protected:
    value_type const *_begin;
    size_type _size;
};

template <typename TYPE>
class Array : public ConstArray<TYPE> {
public:
    typedef TYPE value_type;
    typedef int size_type;
    typedef TYPE const &const_reference;
    typedef TYPE &reference;
    typedef TYPE *iterator;

    Array() : ConstArray<TYPE>() {}
    Array(value_type *ptr, size_type sizeArg) : ConstArray<TYPE>(ptr, sizeArg) {}
    const_reference operator[](int index) const { return ConstArray<TYPE>::_begin[index]; }
    reference operator[](int index) { return const_cast<reference>(ConstArray<TYPE>::_begin[index]); }
    iterator begin() { return const_cast<iterator>(ConstArray<TYPE>::_begin); }
    iterator end() { return const_cast<iterator>(ConstArray<TYPE>::_begin + ConstArray<TYPE>::_size); }
};

typedef std::vector<Index> IndexVector;
typedef Array<Index> IndexArray;
typedef ConstArray<Index> ConstIndexArray;
typedef Array<LocalIndex> LocalIndexArray;
typedef ConstArray<LocalIndex> ConstLocalIndexArray;

} // namespace Vtr

namespace Far {

typedef Vtr::Index Index;
typedef Vtr::LocalIndex LocalIndex;
typedef Vtr::IndexArray IndexArray;
typedef Vtr::LocalIndexArray LocalIndexArray;
typedef Vtr::ConstIndexArray ConstIndexArray;
typedef Vtr::ConstLocalIndexArray ConstLocalIndexArray;

inline bool IndexIsValid(Index index) { return Vtr::IndexIsValid(index); }
static const Index INDEX_INVALID = Vtr::INDEX_INVALID;
static const int VALENCE_LIMIT = Vtr::VALENCE_LIMIT;

} // namespace Far
} // namespace OsdManifold
#endif

// result.h: the figures of a comparison, in order, as numbers or strings (the
// osdm_compare_result of compare.h), their JSON and the short text table.
#ifndef OSDM_COMPARE_RESULT_H
#define OSDM_COMPARE_RESULT_H

#include <cmath>
#include <string>
#include <vector>

#include "compare.h"

struct osdm_compare_result {
    struct Item {
        std::string key;
        bool isString = false, isInteger = false;
        double num = NAN;
        std::string str;
    };
    std::vector<Item> items;
    std::string json;
    std::string warnings;
    osdm_error splineError = {OSDM_OK, ""};
    osdm_error atlasPairError = {OSDM_OK, ""}; // compare --cone-vs-holomorphic

    void num(const std::string &k, double v)
    {
        Item i;
        i.key = k;
        i.num = v;
        items.push_back(i);
    }
    void integer(const std::string &k, double v)
    {
        Item i;
        i.key = k;
        i.num = v;
        i.isInteger = true;
        items.push_back(i);
    }
    void str(const std::string &k, const std::string &v)
    {
        Item i;
        i.key = k;
        i.isString = true;
        i.str = v;
        items.push_back(i);
    }
    const Item *find(const std::string &k) const
    {
        for (const Item &i : items)
            if (i.key == k) return &i;
        return nullptr;
    }
    double value(const std::string &k) const
    {
        const Item *i = find(k);
        return i && !i->isString ? i->num : NAN;
    }
    // Formatted value for tables ("n/a" for null).
    std::string text(const std::string &k) const;
    void buildJson();
};

#endif

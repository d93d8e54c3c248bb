// The Acumen lexer (spec section 2). One scanner serves the whole-file tokenizer and the
// line-at-a-time highlighter entry point; see lexer.h.
#include "core/lang/lexer.h"

#include <locale.h>
#include <algorithm>
#include <charconv>
#include <clocale>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

#include "core/lang/functions.h"

namespace acumen {

namespace {

struct CodeRange {
  char32_t lo, hi;
};

// Unicode letters (general category L*) above U+007F, Unicode 14, generated with Python's
// unicodedata. Java's Character.isLetter, which the 2013 lexer used, is the same set.
constexpr CodeRange kLetters[] = {
    {0xAA, 0xAA},       {0xB5, 0xB5},       {0xBA, 0xBA},       {0xC0, 0xD6},
    {0xD8, 0xF6},       {0xF8, 0x2C1},      {0x2C6, 0x2D1},     {0x2E0, 0x2E4},
    {0x2EC, 0x2EC},     {0x2EE, 0x2EE},     {0x370, 0x374},     {0x376, 0x377},
    {0x37A, 0x37D},     {0x37F, 0x37F},     {0x386, 0x386},     {0x388, 0x38A},
    {0x38C, 0x38C},     {0x38E, 0x3A1},     {0x3A3, 0x3F5},     {0x3F7, 0x481},
    {0x48A, 0x52F},     {0x531, 0x556},     {0x559, 0x559},     {0x560, 0x588},
    {0x5D0, 0x5EA},     {0x5EF, 0x5F2},     {0x620, 0x64A},     {0x66E, 0x66F},
    {0x671, 0x6D3},     {0x6D5, 0x6D5},     {0x6E5, 0x6E6},     {0x6EE, 0x6EF},
    {0x6FA, 0x6FC},     {0x6FF, 0x6FF},     {0x710, 0x710},     {0x712, 0x72F},
    {0x74D, 0x7A5},     {0x7B1, 0x7B1},     {0x7CA, 0x7EA},     {0x7F4, 0x7F5},
    {0x7FA, 0x7FA},     {0x800, 0x815},     {0x81A, 0x81A},     {0x824, 0x824},
    {0x828, 0x828},     {0x840, 0x858},     {0x860, 0x86A},     {0x870, 0x887},
    {0x889, 0x88E},     {0x8A0, 0x8C9},     {0x904, 0x939},     {0x93D, 0x93D},
    {0x950, 0x950},     {0x958, 0x961},     {0x971, 0x980},     {0x985, 0x98C},
    {0x98F, 0x990},     {0x993, 0x9A8},     {0x9AA, 0x9B0},     {0x9B2, 0x9B2},
    {0x9B6, 0x9B9},     {0x9BD, 0x9BD},     {0x9CE, 0x9CE},     {0x9DC, 0x9DD},
    {0x9DF, 0x9E1},     {0x9F0, 0x9F1},     {0x9FC, 0x9FC},     {0xA05, 0xA0A},
    {0xA0F, 0xA10},     {0xA13, 0xA28},     {0xA2A, 0xA30},     {0xA32, 0xA33},
    {0xA35, 0xA36},     {0xA38, 0xA39},     {0xA59, 0xA5C},     {0xA5E, 0xA5E},
    {0xA72, 0xA74},     {0xA85, 0xA8D},     {0xA8F, 0xA91},     {0xA93, 0xAA8},
    {0xAAA, 0xAB0},     {0xAB2, 0xAB3},     {0xAB5, 0xAB9},     {0xABD, 0xABD},
    {0xAD0, 0xAD0},     {0xAE0, 0xAE1},     {0xAF9, 0xAF9},     {0xB05, 0xB0C},
    {0xB0F, 0xB10},     {0xB13, 0xB28},     {0xB2A, 0xB30},     {0xB32, 0xB33},
    {0xB35, 0xB39},     {0xB3D, 0xB3D},     {0xB5C, 0xB5D},     {0xB5F, 0xB61},
    {0xB71, 0xB71},     {0xB83, 0xB83},     {0xB85, 0xB8A},     {0xB8E, 0xB90},
    {0xB92, 0xB95},     {0xB99, 0xB9A},     {0xB9C, 0xB9C},     {0xB9E, 0xB9F},
    {0xBA3, 0xBA4},     {0xBA8, 0xBAA},     {0xBAE, 0xBB9},     {0xBD0, 0xBD0},
    {0xC05, 0xC0C},     {0xC0E, 0xC10},     {0xC12, 0xC28},     {0xC2A, 0xC39},
    {0xC3D, 0xC3D},     {0xC58, 0xC5A},     {0xC5D, 0xC5D},     {0xC60, 0xC61},
    {0xC80, 0xC80},     {0xC85, 0xC8C},     {0xC8E, 0xC90},     {0xC92, 0xCA8},
    {0xCAA, 0xCB3},     {0xCB5, 0xCB9},     {0xCBD, 0xCBD},     {0xCDD, 0xCDE},
    {0xCE0, 0xCE1},     {0xCF1, 0xCF2},     {0xD04, 0xD0C},     {0xD0E, 0xD10},
    {0xD12, 0xD3A},     {0xD3D, 0xD3D},     {0xD4E, 0xD4E},     {0xD54, 0xD56},
    {0xD5F, 0xD61},     {0xD7A, 0xD7F},     {0xD85, 0xD96},     {0xD9A, 0xDB1},
    {0xDB3, 0xDBB},     {0xDBD, 0xDBD},     {0xDC0, 0xDC6},     {0xE01, 0xE30},
    {0xE32, 0xE33},     {0xE40, 0xE46},     {0xE81, 0xE82},     {0xE84, 0xE84},
    {0xE86, 0xE8A},     {0xE8C, 0xEA3},     {0xEA5, 0xEA5},     {0xEA7, 0xEB0},
    {0xEB2, 0xEB3},     {0xEBD, 0xEBD},     {0xEC0, 0xEC4},     {0xEC6, 0xEC6},
    {0xEDC, 0xEDF},     {0xF00, 0xF00},     {0xF40, 0xF47},     {0xF49, 0xF6C},
    {0xF88, 0xF8C},     {0x1000, 0x102A},   {0x103F, 0x103F},   {0x1050, 0x1055},
    {0x105A, 0x105D},   {0x1061, 0x1061},   {0x1065, 0x1066},   {0x106E, 0x1070},
    {0x1075, 0x1081},   {0x108E, 0x108E},   {0x10A0, 0x10C5},   {0x10C7, 0x10C7},
    {0x10CD, 0x10CD},   {0x10D0, 0x10FA},   {0x10FC, 0x1248},   {0x124A, 0x124D},
    {0x1250, 0x1256},   {0x1258, 0x1258},   {0x125A, 0x125D},   {0x1260, 0x1288},
    {0x128A, 0x128D},   {0x1290, 0x12B0},   {0x12B2, 0x12B5},   {0x12B8, 0x12BE},
    {0x12C0, 0x12C0},   {0x12C2, 0x12C5},   {0x12C8, 0x12D6},   {0x12D8, 0x1310},
    {0x1312, 0x1315},   {0x1318, 0x135A},   {0x1380, 0x138F},   {0x13A0, 0x13F5},
    {0x13F8, 0x13FD},   {0x1401, 0x166C},   {0x166F, 0x167F},   {0x1681, 0x169A},
    {0x16A0, 0x16EA},   {0x16F1, 0x16F8},   {0x1700, 0x1711},   {0x171F, 0x1731},
    {0x1740, 0x1751},   {0x1760, 0x176C},   {0x176E, 0x1770},   {0x1780, 0x17B3},
    {0x17D7, 0x17D7},   {0x17DC, 0x17DC},   {0x1820, 0x1878},   {0x1880, 0x1884},
    {0x1887, 0x18A8},   {0x18AA, 0x18AA},   {0x18B0, 0x18F5},   {0x1900, 0x191E},
    {0x1950, 0x196D},   {0x1970, 0x1974},   {0x1980, 0x19AB},   {0x19B0, 0x19C9},
    {0x1A00, 0x1A16},   {0x1A20, 0x1A54},   {0x1AA7, 0x1AA7},   {0x1B05, 0x1B33},
    {0x1B45, 0x1B4C},   {0x1B83, 0x1BA0},   {0x1BAE, 0x1BAF},   {0x1BBA, 0x1BE5},
    {0x1C00, 0x1C23},   {0x1C4D, 0x1C4F},   {0x1C5A, 0x1C7D},   {0x1C80, 0x1C88},
    {0x1C90, 0x1CBA},   {0x1CBD, 0x1CBF},   {0x1CE9, 0x1CEC},   {0x1CEE, 0x1CF3},
    {0x1CF5, 0x1CF6},   {0x1CFA, 0x1CFA},   {0x1D00, 0x1DBF},   {0x1E00, 0x1F15},
    {0x1F18, 0x1F1D},   {0x1F20, 0x1F45},   {0x1F48, 0x1F4D},   {0x1F50, 0x1F57},
    {0x1F59, 0x1F59},   {0x1F5B, 0x1F5B},   {0x1F5D, 0x1F5D},   {0x1F5F, 0x1F7D},
    {0x1F80, 0x1FB4},   {0x1FB6, 0x1FBC},   {0x1FBE, 0x1FBE},   {0x1FC2, 0x1FC4},
    {0x1FC6, 0x1FCC},   {0x1FD0, 0x1FD3},   {0x1FD6, 0x1FDB},   {0x1FE0, 0x1FEC},
    {0x1FF2, 0x1FF4},   {0x1FF6, 0x1FFC},   {0x2071, 0x2071},   {0x207F, 0x207F},
    {0x2090, 0x209C},   {0x2102, 0x2102},   {0x2107, 0x2107},   {0x210A, 0x2113},
    {0x2115, 0x2115},   {0x2119, 0x211D},   {0x2124, 0x2124},   {0x2126, 0x2126},
    {0x2128, 0x2128},   {0x212A, 0x212D},   {0x212F, 0x2139},   {0x213C, 0x213F},
    {0x2145, 0x2149},   {0x214E, 0x214E},   {0x2183, 0x2184},   {0x2C00, 0x2CE4},
    {0x2CEB, 0x2CEE},   {0x2CF2, 0x2CF3},   {0x2D00, 0x2D25},   {0x2D27, 0x2D27},
    {0x2D2D, 0x2D2D},   {0x2D30, 0x2D67},   {0x2D6F, 0x2D6F},   {0x2D80, 0x2D96},
    {0x2DA0, 0x2DA6},   {0x2DA8, 0x2DAE},   {0x2DB0, 0x2DB6},   {0x2DB8, 0x2DBE},
    {0x2DC0, 0x2DC6},   {0x2DC8, 0x2DCE},   {0x2DD0, 0x2DD6},   {0x2DD8, 0x2DDE},
    {0x2E2F, 0x2E2F},   {0x3005, 0x3006},   {0x3031, 0x3035},   {0x303B, 0x303C},
    {0x3041, 0x3096},   {0x309D, 0x309F},   {0x30A1, 0x30FA},   {0x30FC, 0x30FF},
    {0x3105, 0x312F},   {0x3131, 0x318E},   {0x31A0, 0x31BF},   {0x31F0, 0x31FF},
    {0x3400, 0x4DBF},   {0x4E00, 0xA48C},   {0xA4D0, 0xA4FD},   {0xA500, 0xA60C},
    {0xA610, 0xA61F},   {0xA62A, 0xA62B},   {0xA640, 0xA66E},   {0xA67F, 0xA69D},
    {0xA6A0, 0xA6E5},   {0xA717, 0xA71F},   {0xA722, 0xA788},   {0xA78B, 0xA7CA},
    {0xA7D0, 0xA7D1},   {0xA7D3, 0xA7D3},   {0xA7D5, 0xA7D9},   {0xA7F2, 0xA801},
    {0xA803, 0xA805},   {0xA807, 0xA80A},   {0xA80C, 0xA822},   {0xA840, 0xA873},
    {0xA882, 0xA8B3},   {0xA8F2, 0xA8F7},   {0xA8FB, 0xA8FB},   {0xA8FD, 0xA8FE},
    {0xA90A, 0xA925},   {0xA930, 0xA946},   {0xA960, 0xA97C},   {0xA984, 0xA9B2},
    {0xA9CF, 0xA9CF},   {0xA9E0, 0xA9E4},   {0xA9E6, 0xA9EF},   {0xA9FA, 0xA9FE},
    {0xAA00, 0xAA28},   {0xAA40, 0xAA42},   {0xAA44, 0xAA4B},   {0xAA60, 0xAA76},
    {0xAA7A, 0xAA7A},   {0xAA7E, 0xAAAF},   {0xAAB1, 0xAAB1},   {0xAAB5, 0xAAB6},
    {0xAAB9, 0xAABD},   {0xAAC0, 0xAAC0},   {0xAAC2, 0xAAC2},   {0xAADB, 0xAADD},
    {0xAAE0, 0xAAEA},   {0xAAF2, 0xAAF4},   {0xAB01, 0xAB06},   {0xAB09, 0xAB0E},
    {0xAB11, 0xAB16},   {0xAB20, 0xAB26},   {0xAB28, 0xAB2E},   {0xAB30, 0xAB5A},
    {0xAB5C, 0xAB69},   {0xAB70, 0xABE2},   {0xAC00, 0xD7A3},   {0xD7B0, 0xD7C6},
    {0xD7CB, 0xD7FB},   {0xF900, 0xFA6D},   {0xFA70, 0xFAD9},   {0xFB00, 0xFB06},
    {0xFB13, 0xFB17},   {0xFB1D, 0xFB1D},   {0xFB1F, 0xFB28},   {0xFB2A, 0xFB36},
    {0xFB38, 0xFB3C},   {0xFB3E, 0xFB3E},   {0xFB40, 0xFB41},   {0xFB43, 0xFB44},
    {0xFB46, 0xFBB1},   {0xFBD3, 0xFD3D},   {0xFD50, 0xFD8F},   {0xFD92, 0xFDC7},
    {0xFDF0, 0xFDFB},   {0xFE70, 0xFE74},   {0xFE76, 0xFEFC},   {0xFF21, 0xFF3A},
    {0xFF41, 0xFF5A},   {0xFF66, 0xFFBE},   {0xFFC2, 0xFFC7},   {0xFFCA, 0xFFCF},
    {0xFFD2, 0xFFD7},   {0xFFDA, 0xFFDC},   {0x10000, 0x1000B}, {0x1000D, 0x10026},
    {0x10028, 0x1003A}, {0x1003C, 0x1003D}, {0x1003F, 0x1004D}, {0x10050, 0x1005D},
    {0x10080, 0x100FA}, {0x10280, 0x1029C}, {0x102A0, 0x102D0}, {0x10300, 0x1031F},
    {0x1032D, 0x10340}, {0x10342, 0x10349}, {0x10350, 0x10375}, {0x10380, 0x1039D},
    {0x103A0, 0x103C3}, {0x103C8, 0x103CF}, {0x10400, 0x1049D}, {0x104B0, 0x104D3},
    {0x104D8, 0x104FB}, {0x10500, 0x10527}, {0x10530, 0x10563}, {0x10570, 0x1057A},
    {0x1057C, 0x1058A}, {0x1058C, 0x10592}, {0x10594, 0x10595}, {0x10597, 0x105A1},
    {0x105A3, 0x105B1}, {0x105B3, 0x105B9}, {0x105BB, 0x105BC}, {0x10600, 0x10736},
    {0x10740, 0x10755}, {0x10760, 0x10767}, {0x10780, 0x10785}, {0x10787, 0x107B0},
    {0x107B2, 0x107BA}, {0x10800, 0x10805}, {0x10808, 0x10808}, {0x1080A, 0x10835},
    {0x10837, 0x10838}, {0x1083C, 0x1083C}, {0x1083F, 0x10855}, {0x10860, 0x10876},
    {0x10880, 0x1089E}, {0x108E0, 0x108F2}, {0x108F4, 0x108F5}, {0x10900, 0x10915},
    {0x10920, 0x10939}, {0x10980, 0x109B7}, {0x109BE, 0x109BF}, {0x10A00, 0x10A00},
    {0x10A10, 0x10A13}, {0x10A15, 0x10A17}, {0x10A19, 0x10A35}, {0x10A60, 0x10A7C},
    {0x10A80, 0x10A9C}, {0x10AC0, 0x10AC7}, {0x10AC9, 0x10AE4}, {0x10B00, 0x10B35},
    {0x10B40, 0x10B55}, {0x10B60, 0x10B72}, {0x10B80, 0x10B91}, {0x10C00, 0x10C48},
    {0x10C80, 0x10CB2}, {0x10CC0, 0x10CF2}, {0x10D00, 0x10D23}, {0x10E80, 0x10EA9},
    {0x10EB0, 0x10EB1}, {0x10F00, 0x10F1C}, {0x10F27, 0x10F27}, {0x10F30, 0x10F45},
    {0x10F70, 0x10F81}, {0x10FB0, 0x10FC4}, {0x10FE0, 0x10FF6}, {0x11003, 0x11037},
    {0x11071, 0x11072}, {0x11075, 0x11075}, {0x11083, 0x110AF}, {0x110D0, 0x110E8},
    {0x11103, 0x11126}, {0x11144, 0x11144}, {0x11147, 0x11147}, {0x11150, 0x11172},
    {0x11176, 0x11176}, {0x11183, 0x111B2}, {0x111C1, 0x111C4}, {0x111DA, 0x111DA},
    {0x111DC, 0x111DC}, {0x11200, 0x11211}, {0x11213, 0x1122B}, {0x11280, 0x11286},
    {0x11288, 0x11288}, {0x1128A, 0x1128D}, {0x1128F, 0x1129D}, {0x1129F, 0x112A8},
    {0x112B0, 0x112DE}, {0x11305, 0x1130C}, {0x1130F, 0x11310}, {0x11313, 0x11328},
    {0x1132A, 0x11330}, {0x11332, 0x11333}, {0x11335, 0x11339}, {0x1133D, 0x1133D},
    {0x11350, 0x11350}, {0x1135D, 0x11361}, {0x11400, 0x11434}, {0x11447, 0x1144A},
    {0x1145F, 0x11461}, {0x11480, 0x114AF}, {0x114C4, 0x114C5}, {0x114C7, 0x114C7},
    {0x11580, 0x115AE}, {0x115D8, 0x115DB}, {0x11600, 0x1162F}, {0x11644, 0x11644},
    {0x11680, 0x116AA}, {0x116B8, 0x116B8}, {0x11700, 0x1171A}, {0x11740, 0x11746},
    {0x11800, 0x1182B}, {0x118A0, 0x118DF}, {0x118FF, 0x11906}, {0x11909, 0x11909},
    {0x1190C, 0x11913}, {0x11915, 0x11916}, {0x11918, 0x1192F}, {0x1193F, 0x1193F},
    {0x11941, 0x11941}, {0x119A0, 0x119A7}, {0x119AA, 0x119D0}, {0x119E1, 0x119E1},
    {0x119E3, 0x119E3}, {0x11A00, 0x11A00}, {0x11A0B, 0x11A32}, {0x11A3A, 0x11A3A},
    {0x11A50, 0x11A50}, {0x11A5C, 0x11A89}, {0x11A9D, 0x11A9D}, {0x11AB0, 0x11AF8},
    {0x11C00, 0x11C08}, {0x11C0A, 0x11C2E}, {0x11C40, 0x11C40}, {0x11C72, 0x11C8F},
    {0x11D00, 0x11D06}, {0x11D08, 0x11D09}, {0x11D0B, 0x11D30}, {0x11D46, 0x11D46},
    {0x11D60, 0x11D65}, {0x11D67, 0x11D68}, {0x11D6A, 0x11D89}, {0x11D98, 0x11D98},
    {0x11EE0, 0x11EF2}, {0x11FB0, 0x11FB0}, {0x12000, 0x12399}, {0x12480, 0x12543},
    {0x12F90, 0x12FF0}, {0x13000, 0x1342E}, {0x14400, 0x14646}, {0x16800, 0x16A38},
    {0x16A40, 0x16A5E}, {0x16A70, 0x16ABE}, {0x16AD0, 0x16AED}, {0x16B00, 0x16B2F},
    {0x16B40, 0x16B43}, {0x16B63, 0x16B77}, {0x16B7D, 0x16B8F}, {0x16E40, 0x16E7F},
    {0x16F00, 0x16F4A}, {0x16F50, 0x16F50}, {0x16F93, 0x16F9F}, {0x16FE0, 0x16FE1},
    {0x16FE3, 0x16FE3}, {0x17000, 0x187F7}, {0x18800, 0x18CD5}, {0x18D00, 0x18D08},
    {0x1AFF0, 0x1AFF3}, {0x1AFF5, 0x1AFFB}, {0x1AFFD, 0x1AFFE}, {0x1B000, 0x1B122},
    {0x1B150, 0x1B152}, {0x1B164, 0x1B167}, {0x1B170, 0x1B2FB}, {0x1BC00, 0x1BC6A},
    {0x1BC70, 0x1BC7C}, {0x1BC80, 0x1BC88}, {0x1BC90, 0x1BC99}, {0x1D400, 0x1D454},
    {0x1D456, 0x1D49C}, {0x1D49E, 0x1D49F}, {0x1D4A2, 0x1D4A2}, {0x1D4A5, 0x1D4A6},
    {0x1D4A9, 0x1D4AC}, {0x1D4AE, 0x1D4B9}, {0x1D4BB, 0x1D4BB}, {0x1D4BD, 0x1D4C3},
    {0x1D4C5, 0x1D505}, {0x1D507, 0x1D50A}, {0x1D50D, 0x1D514}, {0x1D516, 0x1D51C},
    {0x1D51E, 0x1D539}, {0x1D53B, 0x1D53E}, {0x1D540, 0x1D544}, {0x1D546, 0x1D546},
    {0x1D54A, 0x1D550}, {0x1D552, 0x1D6A5}, {0x1D6A8, 0x1D6C0}, {0x1D6C2, 0x1D6DA},
    {0x1D6DC, 0x1D6FA}, {0x1D6FC, 0x1D714}, {0x1D716, 0x1D734}, {0x1D736, 0x1D74E},
    {0x1D750, 0x1D76E}, {0x1D770, 0x1D788}, {0x1D78A, 0x1D7A8}, {0x1D7AA, 0x1D7C2},
    {0x1D7C4, 0x1D7CB}, {0x1DF00, 0x1DF1E}, {0x1E100, 0x1E12C}, {0x1E137, 0x1E13D},
    {0x1E14E, 0x1E14E}, {0x1E290, 0x1E2AD}, {0x1E2C0, 0x1E2EB}, {0x1E7E0, 0x1E7E6},
    {0x1E7E8, 0x1E7EB}, {0x1E7ED, 0x1E7EE}, {0x1E7F0, 0x1E7FE}, {0x1E800, 0x1E8C4},
    {0x1E900, 0x1E943}, {0x1E94B, 0x1E94B}, {0x1EE00, 0x1EE03}, {0x1EE05, 0x1EE1F},
    {0x1EE21, 0x1EE22}, {0x1EE24, 0x1EE24}, {0x1EE27, 0x1EE27}, {0x1EE29, 0x1EE32},
    {0x1EE34, 0x1EE37}, {0x1EE39, 0x1EE39}, {0x1EE3B, 0x1EE3B}, {0x1EE42, 0x1EE42},
    {0x1EE47, 0x1EE47}, {0x1EE49, 0x1EE49}, {0x1EE4B, 0x1EE4B}, {0x1EE4D, 0x1EE4F},
    {0x1EE51, 0x1EE52}, {0x1EE54, 0x1EE54}, {0x1EE57, 0x1EE57}, {0x1EE59, 0x1EE59},
    {0x1EE5B, 0x1EE5B}, {0x1EE5D, 0x1EE5D}, {0x1EE5F, 0x1EE5F}, {0x1EE61, 0x1EE62},
    {0x1EE64, 0x1EE64}, {0x1EE67, 0x1EE6A}, {0x1EE6C, 0x1EE72}, {0x1EE74, 0x1EE77},
    {0x1EE79, 0x1EE7C}, {0x1EE7E, 0x1EE7E}, {0x1EE80, 0x1EE89}, {0x1EE8B, 0x1EE9B},
    {0x1EEA1, 0x1EEA3}, {0x1EEA5, 0x1EEA9}, {0x1EEAB, 0x1EEBB}, {0x20000, 0x2A6DF},
    {0x2A700, 0x2B738}, {0x2B740, 0x2B81D}, {0x2B820, 0x2CEA1}, {0x2CEB0, 0x2EBE0},
    {0x2F800, 0x2FA1D}, {0x30000, 0x3134A},
};

bool isUnicodeLetter(char32_t c) {
  auto it = std::upper_bound(std::begin(kLetters), std::end(kLetters), c,
                             [](char32_t v, const CodeRange& r) { return v < r.lo; });
  if (it == std::begin(kLetters)) return false;
  --it;
  return c <= it->hi;
}

// Decodes one UTF-8 code point at s[i]. Returns its length in bytes, or 0 when the bytes there
// are not valid UTF-8 (overlong forms, surrogates and values above U+10FFFF are invalid).
size_t decodeUtf8(std::string_view s, size_t i, char32_t& cp) {
  auto b = [&](size_t k) { return static_cast<unsigned char>(s[i + k]); };
  unsigned char c = b(0);
  if (c < 0x80) {
    cp = c;
    return 1;
  }
  size_t len;
  char32_t v;
  if ((c & 0xE0) == 0xC0) {
    len = 2;
    v = c & 0x1F;
  } else if ((c & 0xF0) == 0xE0) {
    len = 3;
    v = c & 0x0F;
  } else if ((c & 0xF8) == 0xF0) {
    len = 4;
    v = c & 0x07;
  } else {
    return 0;
  }
  if (i + len > s.size()) return 0;
  for (size_t k = 1; k < len; ++k) {
    if ((b(k) & 0xC0) != 0x80) return 0;
    v = (v << 6) | (b(k) & 0x3F);
  }
  static constexpr char32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
  if (v < kMin[len] || v > 0x10FFFF || (v >= 0xD800 && v <= 0xDFFF)) return 0;
  cp = v;
  return len;
}

bool isDigit(char c) {
  return c >= '0' && c <= '9';
}

// Doubles are read in the "C" locale whatever the process locale is (Qt sets it from the
// environment, and a decimal comma would break "1.5").
double parseDouble(std::string_view spelling) {
  double v = 0;
  auto [p, ec] = std::from_chars(spelling.data(), spelling.data() + spelling.size(), v);
  if (ec == std::errc() && p == spelling.data() + spelling.size()) return v;
  // Out of range: let strtod give +inf or the correctly rounded subnormal/zero, as Java does.
  static locale_t cLocale = newlocale(LC_ALL_MASK, "C", static_cast<locale_t>(0));
  std::string s(spelling);
  return strtod_l(s.c_str(), nullptr, cLocale);
}

std::string describeChar(char32_t c) {
  char buf[32];
  if (c >= 0x21 && c < 0x7F) {
    std::snprintf(buf, sizeof buf, "'%c'", static_cast<char>(c));
  } else {
    std::snprintf(buf, sizeof buf, "U+%04X", static_cast<unsigned>(c));
  }
  return buf;
}

class Scanner {
 public:
  Scanner(std::string_view text, const LexOptions& opts, Diagnostics* diags)
      : text_(text), opts_(opts), diags_(diags) {}

  bool inBlockComment = false;  // line mode: a block comment continues from the previous line
  bool lineMode = false;
  bool stopped = false;  // file mode: too many errors

  // Scans the next token (comments and error tokens included). False at the end of the text.
  bool next(Token& t);

 private:
  void report(DiagKind kind, SourceRange r, std::string msg);
  void checkUtf8(size_t b, size_t e, Token& t);
  void scanBlockCommentRest(size_t from, Token& t);
  void scanNumber(Token& t);
  void scanString(Token& t);
  void scanIdent(Token& t);
  void scanErrorRun(Token& t);
  bool scanOperator(Token& t);
  // Which kind of trouble starts at pos: 0 none, 1 invalid UTF-8, 2 illegal character.
  int troubleAt(size_t pos, size_t* len, char32_t* cp) const;
  // The directive token ("#include", "#semantics") starting at pos, or Tok::EndOfFile.
  Tok directiveAt(size_t pos) const;

  uint32_t u32(size_t v) const { return static_cast<uint32_t>(v); }
  char at(size_t i) const { return i < text_.size() ? text_[i] : '\0'; }

  std::string_view text_;
  const LexOptions& opts_;
  Diagnostics* diags_;
  size_t pos_ = 0;
  size_t errors_ = 0;
};

void Scanner::report(DiagKind kind, SourceRange r, std::string msg) {
  if (!diags_ || stopped) return;
  if (errors_ >= opts_.maxErrors) {
    diags_->error(DiagKind::Other, r, "too many lexical errors; stopping here");
    stopped = true;
    return;
  }
  ++errors_;
  diags_->error(kind, r, std::move(msg));
}

// Comments and strings may hold any character, but the text must still be valid UTF-8.
void Scanner::checkUtf8(size_t b, size_t e, Token& t) {
  size_t i = b;
  while (i < e) {
    if (static_cast<unsigned char>(text_[i]) < 0x80) {
      ++i;
      continue;
    }
    char32_t cp;
    size_t len = decodeUtf8(text_.substr(0, e), i, cp);
    if (len) {
      i += len;
      continue;
    }
    size_t start = i;
    while (i < e && decodeUtf8(text_.substr(0, e), i, cp) == 0) ++i;
    t.flags |= TokLexError;
    char buf[64];
    std::snprintf(buf, sizeof buf, "invalid UTF-8 byte 0x%02X",
                  static_cast<unsigned>(static_cast<unsigned char>(text_[start])));
    report(DiagKind::InvalidUtf8, {u32(start), u32(i)}, buf);
  }
}

void Scanner::scanBlockCommentRest(size_t from, Token& t) {
  size_t close = text_.find("*/", from);
  t.kind = Tok::Comment;
  if (close == std::string_view::npos) {
    pos_ = text_.size();
    if (lineMode) {
      inBlockComment = true;
    } else {
      t.flags |= TokLexError | TokUnterminated;
      report(DiagKind::UnclosedComment, {t.range.begin, t.range.begin + 2},
             "unclosed comment: '/*' without a matching '*/'");
    }
  } else {
    pos_ = close + 2;
    inBlockComment = false;
  }
  t.range.end = u32(pos_);
  checkUtf8(from, std::min(pos_, text_.size()), t);
}

// Int   = Digit { Digit }
// Float = Digit { Digit } "." { Digit } [ ("e"|"E") ["+"|"-"] Digit { Digit } ]   (QUIRK-1)
void Scanner::scanNumber(Token& t) {
  size_t p = pos_;
  while (isDigit(at(p))) ++p;
  // "1..2" is 1, "..", 2 (the interval syntax), so a point followed by a point is not ours.
  // QUIRK-13: the 2015 lexer takes "3." first, so there "3..5" is 3., '.', 5.
  bool isFloat = at(p) == '.' && (opts_.dialect2015 || at(p + 1) != '.');
  if (isFloat) {
    ++p;
    while (isDigit(at(p))) ++p;
    if (at(p) == 'e' || at(p) == 'E') {
      size_t q = p + 1;
      if (at(q) == '+' || at(q) == '-') ++q;
      if (isDigit(at(q))) {
        while (isDigit(at(q))) ++q;
        p = q;
      }
    }
  }
  t.range.end = u32(p);
  std::string_view spelling = text_.substr(pos_, p - pos_);
  if (isFloat) {
    t.kind = Tok::FloatLit;
    t.dval = parseDouble(spelling);
  } else {
    t.kind = Tok::IntLit;
    uint64_t v = 0;
    bool tooLarge = false;
    for (char c : spelling) {
      v = v * 10 + static_cast<uint64_t>(c - '0');
      if (v > 2147483647u) {
        tooLarge = true;
        break;
      }
    }
    if (tooLarge) {
      t.flags |= TokLexError;
      report(DiagKind::IntegerTooLarge, t.range,
             "integer literal " + std::string(spelling) + " too large (the maximum is 2147483647)");
    } else {
      t.ival = static_cast<int32_t>(v);
    }
  }
  pos_ = p;
}

// String = '"' { any character except '"' and line end } '"'   (no escapes)
void Scanner::scanString(Token& t) {
  t.kind = Tok::StringLit;
  size_t p = pos_ + 1;
  while (p < text_.size() && text_[p] != '"' && text_[p] != '\n' && text_[p] != '\r') ++p;
  if (p < text_.size() && text_[p] == '"') {
    pos_ = p + 1;
    t.range.end = u32(pos_);
  } else {
    pos_ = p;
    t.range.end = u32(p);
    t.flags |= TokLexError | TokUnterminated;
    report(DiagKind::UnclosedString, t.range,
           "unclosed string: '\"' expected before the end of the line");
  }
  checkUtf8(t.range.begin, t.range.end, t);
}

void Scanner::scanIdent(Token& t) {
  size_t p = pos_;
  bool first = true;
  while (p < text_.size()) {
    char32_t cp;
    size_t len = decodeUtf8(text_, p, cp);
    if (!len || !(first ? isIdentStart(cp) : isIdentContinue(cp))) break;
    p += len;
    first = false;
  }
  pos_ = p;
  t.range.end = u32(p);
  t.kind =
      keywordKind(text_.substr(t.range.begin, p - t.range.begin), opts_.ext, opts_.dialect2015);
}

Tok Scanner::directiveAt(size_t pos) const {
  for (auto [word, kind] : {std::pair<std::string_view, Tok>{"#include", Tok::HashInclude},
                            std::pair<std::string_view, Tok>{"#semantics", Tok::HashSemantics}}) {
    if (text_.substr(pos, word.size()) != word) continue;
    char32_t cp;
    size_t end = pos + word.size();
    if (end < text_.size() && decodeUtf8(text_, end, cp) && isIdentContinue(cp)) continue;
    return kind;
  }
  return Tok::EndOfFile;
}

int Scanner::troubleAt(size_t pos, size_t* len, char32_t* cp) const {
  unsigned char c = static_cast<unsigned char>(text_[pos]);
  if (c < 0x80) {
    *len = 1;
    *cp = c;
    switch (c) {
      case '#':
        return directiveAt(pos) != Tok::EndOfFile ? 0 : 2;
      case '?':
        return opts_.dialect2015 ? 0 : 2;
      case '!':
      case '$':
      case '\\':
      case '`':
      case 0x7F:
        return 2;
      case '~':  // no '~' at all in the 2015 dialect (DIALECT-2015 1.3)
        return at(pos + 1) == '=' && !opts_.dialect2015 ? 0 : 2;
      default:
        return 0;
    }
  }
  *len = decodeUtf8(text_, pos, *cp);
  if (*len == 0) {
    *len = 1;
    return 1;
  }
  return isIdentStart(*cp) ? 0 : 2;
}

// A run of illegal characters, or of invalid UTF-8 bytes, becomes one error token and one
// diagnostic, so that binary garbage gives a readable report.
void Scanner::scanErrorRun(Token& t) {
  size_t len;
  char32_t cp;
  int kind = troubleAt(pos_, &len, &cp);
  char32_t firstCp = cp;
  unsigned firstByte = static_cast<unsigned char>(text_[pos_]);
  size_t p = pos_ + len;
  while (p < text_.size()) {
    size_t l2;
    char32_t c2;
    if (troubleAt(p, &l2, &c2) != kind) break;
    p += l2;
  }
  t.kind = Tok::Error;
  t.flags |= TokLexError;
  t.range.end = u32(p);
  pos_ = p;
  if (kind == 1) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "invalid UTF-8 byte 0x%02X", firstByte);
    report(DiagKind::InvalidUtf8, t.range, buf);
  } else {
    report(DiagKind::IllegalCharacter, t.range, "illegal character " + describeChar(firstCp));
  }
}

// Longest match among the symbol tokens of spec 2.5.
// clang-format off
bool Scanner::scanOperator(Token& t) {
  char c = at(pos_), c1 = at(pos_ + 1), c2 = at(pos_ + 2), c3 = at(pos_ + 3);
  Tok k;
  size_t n = 1;
  switch (c) {
    case '(': k = Tok::LParen; break;
    case ')': k = Tok::RParen; break;
    case '[': k = Tok::LBracket; break;
    case ']': k = Tok::RBracket; break;
    case '{': k = Tok::LBrace; break;
    case '}': k = Tok::RBrace; break;
    case ';': k = Tok::Semi; break;
    case ',': k = Tok::Comma; break;
    case '\'': k = Tok::Prime; break;
    case '@': k = Tok::At; break;
    case '?': k = Tok::Question; break;
    case '#':
      k = directiveAt(pos_);
      n = k == Tok::HashInclude ? 8 : 10;
      break;
    case '*': k = Tok::Star; break;
    case '/': k = Tok::Slash; break;
    case '^': k = Tok::Caret; break;
    case '%': k = Tok::Percent; break;
    case '-':
      if (c1 == '>' && opts_.dialect2015) k = Tok::Arrow, n = 2;
      else k = Tok::Minus;
      break;
    case ':':
      if (c1 == '=') k = Tok::ColonEq, n = 2;
      else k = Tok::Colon;
      break;
    case '=':
      // QUIRK-2: "=[i]" and "=[t]" are single tokens, even in "p=[i]".
      if (c1 == '[' && (c2 == 'i' || c2 == 't') && c3 == ']') k = c2 == 'i' ? Tok::EqI : Tok::EqT, n = 4;
      else if (c1 == '=') k = Tok::EqEq, n = 2;
      else k = Tok::Equals;
      break;
    case '+':
      if (c1 == '/' && c2 == '-') k = Tok::PlusMinus, n = 3;
      else k = Tok::Plus;
      break;
    case '.':
      n = 2;
      switch (c1) {
        case '+': k = Tok::DotPlus; break;
        case '-': k = Tok::DotMinus; break;
        case '*': k = Tok::DotStar; break;
        case '/': k = Tok::DotSlash; break;
        case '^': k = Tok::DotCaret; break;
        case '.': k = Tok::DotDot; break;
        default: k = Tok::Dot, n = 1;
      }
      break;
    case '<':
      if (c1 == '=') k = Tok::Le, n = 2;
      else if (c1 == '<') k = Tok::Shl, n = 2;
      else if (c1 == '>' && opts_.dialect2015) k = Tok::LtGt, n = 2;
      else k = Tok::Lt;
      break;
    case '>':
      if (c1 == '=') k = Tok::Ge, n = 2;
      else if (c1 == '>') k = Tok::Shr, n = 2;
      else k = Tok::Gt;
      break;
    case '~':
      if (c1 != '=' || opts_.dialect2015) return false;
      k = Tok::Neq, n = 2;
      break;
    case '&':
      if (c1 == '&') k = Tok::AndAnd, n = 2;
      else k = Tok::Amp;
      break;
    case '|':
      if (c1 == '|') k = Tok::OrOr, n = 2;
      else k = Tok::Pipe;
      break;
    default:
      return false;
  }
  t.kind = k;
  pos_ += n;
  t.range.end = u32(pos_);
  return true;
}
// clang-format on

bool Scanner::next(Token& t) {
  t = Token{};
  if (stopped) return false;
  if (inBlockComment) {
    if (pos_ >= text_.size()) return false;  // an empty line inside a block comment
    t.range = {u32(pos_), u32(pos_)};
    scanBlockCommentRest(pos_, t);
    return true;
  }
  // Spec 2.1: every character up to U+0020 is white space.
  while (pos_ < text_.size() && static_cast<unsigned char>(text_[pos_]) <= 0x20) ++pos_;
  if (pos_ >= text_.size()) return false;
  t.range = {u32(pos_), u32(pos_)};
  char c = text_[pos_];
  if (c == '/' && at(pos_ + 1) == '/') {
    size_t p = pos_;
    while (p < text_.size() && text_[p] != '\n' && text_[p] != '\r') ++p;
    t.kind = Tok::Comment;
    t.range.end = u32(p);
    checkUtf8(pos_, p, t);
    pos_ = p;
    return true;
  }
  if (c == '/' && at(pos_ + 1) == '*') {
    scanBlockCommentRest(pos_ + 2, t);
    return true;
  }
  if (isDigit(c)) {
    scanNumber(t);
    return true;
  }
  if (c == '"') {
    scanString(t);
    return true;
  }
  size_t len;
  char32_t cp;
  int trouble = troubleAt(pos_, &len, &cp);
  if (trouble == 0 && isIdentStart(cp)) {
    scanIdent(t);
    return true;
  }
  if (trouble == 0 && scanOperator(t)) return true;
  scanErrorRun(t);
  return true;
}

struct Word {
  std::string_view text;
  Tok kind;
};

constexpr Word kKeywords[] = {
    {"class", Tok::KwClass},
    {"end", Tok::KwEnd},
    {"private", Tok::KwPrivate},
    {"if", Tok::KwIf},
    {"else", Tok::KwElse},
    {"switch", Tok::KwSwitch},
    {"case", Tok::KwCase},
    {"for", Tok::KwFor},
    {"in", Tok::KwIn},
    {"sum", Tok::KwSum},
    {"let", Tok::KwLet},
    {"create", Tok::KwCreate},
    {"terminate", Tok::KwTerminate},
    {"move", Tok::KwMove},
    {"type", Tok::KwType},
    {"claim", Tok::KwClaim},
    {"true", Tok::KwTrue},
    {"false", Tok::KwFalse},
    {"none", Tok::KwNone},
    {"Continuous", Tok::KwContinuous},
    {"Discrete", Tok::KwDiscrete},
    {"implicit", Tok::KwImplicit},
    {"lagrange", Tok::KwLagrange},
    {"over", Tok::KwOver},
    {"forces", Tok::KwForces},
};

// DIALECT-2015 1.2. 'class', 'private', 'switch' and 'type' are not reserved there.
constexpr Word kKeywords2015[] = {
    {"model", Tok::KwModel},
    {"initially", Tok::KwInitially},
    {"always", Tok::KwAlways},
    {"if", Tok::KwIf},
    {"then", Tok::KwThen},
    {"elseif", Tok::KwElseif},
    {"else", Tok::KwElse},
    {"noelse", Tok::KwNoelse},
    {"match", Tok::KwMatch},
    {"with", Tok::KwWith},
    {"foreach", Tok::KwForeach},
    {"in", Tok::KwIn},
    {"do", Tok::KwDo},
    {"create", Tok::KwCreate},
    {"terminate", Tok::KwTerminate},
    {"move", Tok::KwMove},
    {"claim", Tok::KwClaim},
    {"hypothesis", Tok::KwHypothesis},
    {"let", Tok::KwLet},
    {"sum", Tok::KwSum},
    {"for", Tok::KwFor},
    {"typeOf", Tok::KwTypeOf},
    {"true", Tok::KwTrue},
    {"false", Tok::KwFalse},
    {"cross", Tok::KwCross},
    {"dot", Tok::KwDot},
    {"zeros", Tok::KwZeros},
    {"ones", Tok::KwOnes},
    {"_3D", Tok::Kw3D},
    {"_plot", Tok::KwPlot},
    {"end", Tok::KwEnd},
    {"init", Tok::KwInit},
    {"case", Tok::KwCase},
    {"none", Tok::KwNone},
    {"Initial", Tok::KwInitial},
    {"Discrete", Tok::KwDiscrete},
    {"Continuous", Tok::KwContinuous},
    {"FixedPoint", Tok::KwFixedPoint},
    // EXT (L 14.3) in both dialects.
    {"implicit", Tok::KwImplicit},
    {"lagrange", Tok::KwLagrange},
    {"over", Tok::KwOver},
    {"forces", Tok::KwForces},
};

// The symbolic operators, highlighted like the functions of core/lang/functions.h.
constexpr std::string_view kSymbolicOperators[] = {"partial", "ddt", "dif"};

constexpr std::string_view kConstants[] = {"pi",    "red",    "green", "blue",   "white",
                                           "black", "yellow", "cyan",  "magenta"};

constexpr std::string_view kSpecial[] = {"self",      "parent",    "children", "className", "Main",
                                         "Simulator", "simulator", "_3D",      "_3DView"};

template <size_t N>
bool contains(const std::string_view (&list)[N], std::string_view w) {
  return std::find(std::begin(list), std::end(list), w) != std::end(list);
}

}  // namespace

bool isIdentStart(char32_t c) {
  if (c < 0x80) return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  return isUnicodeLetter(c);
}

bool isIdentContinue(char32_t c) {
  return isIdentStart(c) || (c >= '0' && c <= '9');
}

Tok keywordKind(std::string_view word, bool ext, bool dialect2015) {
  if (word.size() < 2 || word.size() > 10) return Tok::Ident;
  if (dialect2015) {
    for (const Word& w : kKeywords2015) {
      if (w.text == word) {
        if (!ext && w.kind >= Tok::KwImplicit && w.kind <= Tok::KwForces) return Tok::Ident;
        return w.kind;
      }
    }
    return Tok::Ident;
  }
  for (const Word& w : kKeywords) {
    if (w.text == word) {
      if (!ext && w.kind >= Tok::KwImplicit) return Tok::Ident;
      return w.kind;
    }
  }
  return Tok::Ident;
}

bool isBuiltinFunction(std::string_view ident) {
  return findFunction(ident) != nullptr || contains(kSymbolicOperators, ident);
}
bool isBuiltinConstant(std::string_view ident) {
  return contains(kConstants, ident);
}

NameClass classifyName(std::string_view ident) {
  if (isBuiltinFunction(ident)) return NameClass::BuiltinFunction;
  if (isBuiltinConstant(ident)) return NameClass::BuiltinConstant;
  if (contains(kSpecial, ident)) return NameClass::SpecialName;
  return NameClass::Plain;
}

LexState lexLine(std::string_view line, LexState in, std::vector<Token>& out,
                 const LexOptions& opts) {
  Scanner s(line, opts, nullptr);
  s.lineMode = true;
  s.inBlockComment = in.inBlockComment;
  Token t;
  while (s.next(t)) out.push_back(t);
  return LexState{s.inBlockComment};
}

void lexEach(std::string_view text, const LexOptions& opts,
             const std::function<bool(const Token&)>& f) {
  Scanner s(text, opts, nullptr);
  s.lineMode = true;
  Token t;
  while (s.next(t))
    if (!f(t)) return;
}

std::vector<Token> tokenize(std::string_view text, Diagnostics& diags, const LexOptions& opts) {
  std::vector<Token> out;
  out.reserve(text.size() / 2 + 1);  // an upper bound for models; untouched pages cost nothing
  Scanner s(text, opts, &diags);
  Token t;
  while (s.next(t)) {
    if (t.kind == Tok::Comment && !opts.keepComments) continue;
    if (t.kind == Tok::Error && !opts.keepErrorTokens) continue;
    out.push_back(t);
  }
  Token eof;
  eof.kind = Tok::EndOfFile;
  eof.range = {static_cast<uint32_t>(text.size()), static_cast<uint32_t>(text.size())};
  out.push_back(eof);
  return out;
}

std::vector<Token> tokenize(const SourceFile& file, Diagnostics& diags, const LexOptions& opts) {
  return tokenize(std::string_view(file.text()), diags, opts);
}

// clang-format off
const char* tokenSpelling(Tok k) {
  switch (k) {
    case Tok::KwClass: return "class";
    case Tok::KwEnd: return "end";
    case Tok::KwPrivate: return "private";
    case Tok::KwIf: return "if";
    case Tok::KwElse: return "else";
    case Tok::KwSwitch: return "switch";
    case Tok::KwCase: return "case";
    case Tok::KwFor: return "for";
    case Tok::KwIn: return "in";
    case Tok::KwSum: return "sum";
    case Tok::KwLet: return "let";
    case Tok::KwCreate: return "create";
    case Tok::KwTerminate: return "terminate";
    case Tok::KwMove: return "move";
    case Tok::KwType: return "type";
    case Tok::KwClaim: return "claim";
    case Tok::KwTrue: return "true";
    case Tok::KwFalse: return "false";
    case Tok::KwNone: return "none";
    case Tok::KwContinuous: return "Continuous";
    case Tok::KwDiscrete: return "Discrete";
    case Tok::KwImplicit: return "implicit";
    case Tok::KwLagrange: return "lagrange";
    case Tok::KwOver: return "over";
    case Tok::KwForces: return "forces";
    case Tok::KwModel: return "model";
    case Tok::KwInitially: return "initially";
    case Tok::KwAlways: return "always";
    case Tok::KwThen: return "then";
    case Tok::KwElseif: return "elseif";
    case Tok::KwNoelse: return "noelse";
    case Tok::KwMatch: return "match";
    case Tok::KwWith: return "with";
    case Tok::KwForeach: return "foreach";
    case Tok::KwDo: return "do";
    case Tok::KwHypothesis: return "hypothesis";
    case Tok::KwTypeOf: return "typeOf";
    case Tok::KwCross: return "cross";
    case Tok::KwDot: return "dot";
    case Tok::KwZeros: return "zeros";
    case Tok::KwOnes: return "ones";
    case Tok::Kw3D: return "_3D";
    case Tok::KwPlot: return "_plot";
    case Tok::KwInit: return "init";
    case Tok::KwInitial: return "Initial";
    case Tok::KwFixedPoint: return "FixedPoint";
    case Tok::HashInclude: return "#include";
    case Tok::HashSemantics: return "#semantics";
    case Tok::LtGt: return "<>";
    case Tok::Question: return "?";
    case Tok::Arrow: return "->";
    case Tok::LParen: return "(";
    case Tok::RParen: return ")";
    case Tok::LBracket: return "[";
    case Tok::RBracket: return "]";
    case Tok::LBrace: return "{";
    case Tok::RBrace: return "}";
    case Tok::Semi: return ";";
    case Tok::Comma: return ",";
    case Tok::Prime: return "'";
    case Tok::Dot: return ".";
    case Tok::Colon: return ":";
    case Tok::At: return "@";
    case Tok::Equals: return "=";
    case Tok::ColonEq: return ":=";
    case Tok::EqI: return "=[i]";
    case Tok::EqT: return "=[t]";
    case Tok::Plus: return "+";
    case Tok::Minus: return "-";
    case Tok::Star: return "*";
    case Tok::Slash: return "/";
    case Tok::Caret: return "^";
    case Tok::Percent: return "%";
    case Tok::DotPlus: return ".+";
    case Tok::DotMinus: return ".-";
    case Tok::DotStar: return ".*";
    case Tok::DotSlash: return "./";
    case Tok::DotCaret: return ".^";
    case Tok::Lt: return "<";
    case Tok::Gt: return ">";
    case Tok::Le: return "<=";
    case Tok::Ge: return ">=";
    case Tok::EqEq: return "==";
    case Tok::Neq: return "~=";
    case Tok::AndAnd: return "&&";
    case Tok::OrOr: return "||";
    case Tok::Amp: return "&";
    case Tok::Pipe: return "|";
    case Tok::Shl: return "<<";
    case Tok::Shr: return ">>";
    case Tok::DotDot: return "..";
    case Tok::PlusMinus: return "+/-";
    default: return nullptr;
  }
}

const char* tokenKindName(Tok k) {
  switch (k) {
    case Tok::EndOfFile: return "end of file";
    case Tok::Error: return "illegal character";
    case Tok::Comment: return "comment";
    case Tok::Ident: return "identifier";
    case Tok::IntLit: return "integer";
    case Tok::FloatLit: return "number";
    case Tok::StringLit: return "string";
    default: return tokenSpelling(k);
  }
}
// clang-format on

}  // namespace acumen

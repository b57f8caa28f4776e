// Codecs: NumPy, CSV and JSON forms, version checks, sidecars.
#include "engine/host_registry.h"
#include "engine/value_files.h"
#include "test_env.h"

#include <pipe/error.h>
#include <pipe/io.h>
#include <pipe/row_matrix.h>
#include <pipe/types.h>
#include <pipe/vocab/tet_mesh.h>
#include <pipe/vocab/trials.h>
#include <pipe/yaml.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace pipeline;

TEST(Values, NpyRoundTripKeepsShapeOrderAndBits) {
  pipe_test::TempDir dir;
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, std::nextafter(6.0, 7.0);
  io::write_npy(dir / "m.npy", m);
  EXPECT_EQ(io::read_npy(dir / "m.npy"), m);
  const std::string bytes = io::read_file(dir / "m.npy");
  EXPECT_EQ(bytes.substr(0, 6), "\x93NUMPY");
  EXPECT_NE(bytes.find("'shape': (2, 3)"), std::string::npos);
  EXPECT_EQ((bytes.size() - 2 * 3 * 8) % 64, 0u);  // header padded to 64 bytes
}

// A .npy written by NumPy in another dtype or order, with `pad` extra header bytes (a hand-made
// file need not align its data).
std::string npy_file(const std::string& descr, bool fortran, const std::string& payload, size_t pad) {
  std::string header = "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") + ", 'shape': (2, 3), }";
  header.append(pad, ' ');
  header.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(header.size() & 0xff));
  out.push_back(static_cast<char>(header.size() >> 8));
  return out + header + payload;
}

template <class T>
std::string raw_bytes(std::initializer_list<T> values) {
  std::string out;
  for (T v : values) out.append(reinterpret_cast<const char*>(&v), sizeof(T));
  return out;
}

TEST(Values, NpyReaderConvertsEveryDtypeInBothOrdersAlignedOrNot) {
  pipe_test::TempDir dir;
  Eigen::MatrixXd expected(2, 3);
  expected << 1, 2, 3, 4, 5, 6;
  const std::vector<std::pair<std::string, std::pair<std::string, std::string>>> cases = {
      {"<f8", {raw_bytes<double>({1, 2, 3, 4, 5, 6}), raw_bytes<double>({1, 4, 2, 5, 3, 6})}},
      {"<f4", {raw_bytes<float>({1, 2, 3, 4, 5, 6}), raw_bytes<float>({1, 4, 2, 5, 3, 6})}},
      {"<i8", {raw_bytes<int64_t>({1, 2, 3, 4, 5, 6}), raw_bytes<int64_t>({1, 4, 2, 5, 3, 6})}},
      {"<i4", {raw_bytes<int32_t>({1, 2, 3, 4, 5, 6}), raw_bytes<int32_t>({1, 4, 2, 5, 3, 6})}},
      {"|u1", {raw_bytes<uint8_t>({1, 2, 3, 4, 5, 6}), raw_bytes<uint8_t>({1, 4, 2, 5, 3, 6})}}};
  for (const auto& [descr, payloads] : cases)
    for (size_t pad = 0; pad < 8; ++pad) {  // every alignment of the data
      io::write_file_atomic(dir / "c.npy", npy_file(descr, false, payloads.first, pad));
      EXPECT_EQ(io::read_npy(dir / "c.npy"), expected) << descr << " C order, pad " << pad;
      io::write_file_atomic(dir / "f.npy", npy_file(descr, true, payloads.second, pad));
      EXPECT_EQ(io::read_npy(dir / "f.npy"), expected) << descr << " Fortran order, pad " << pad;
      EXPECT_EQ(io::read_npy_rows(dir / "c.npy"), RowMatrix(expected)) << descr << " C order into rows, pad " << pad;
      EXPECT_EQ(io::read_npy_rows(dir / "f.npy"), RowMatrix(expected)) << descr << " Fortran order into rows, pad " << pad;
    }
}

// Frames x vertices are kept row-major: written as C order without a transposed copy and read
// back with the same bits, the same bytes as a column-major matrix of the same values gives.
TEST(Values, RowMajorNpyRoundTripKeepsOrderAndBits) {
  pipe_test::TempDir dir;
  RowMatrix m(3, 4);
  m << 1, 2, 3, 4, 5, 6, 7, std::nextafter(8.0, 9.0), -0.0, 1e-310, 1e300, -3;
  io::write_npy_rows(dir / "rows.npy", m);
  io::write_npy(dir / "cols.npy", Eigen::MatrixXd(m));
  EXPECT_EQ(io::read_file(dir / "rows.npy"), io::read_file(dir / "cols.npy"));
  const RowMatrix back = io::read_npy_rows(dir / "rows.npy");
  ASSERT_EQ(back.rows(), 3);
  ASSERT_EQ(back.cols(), 4);
  EXPECT_EQ(std::memcmp(back.data(), m.data(), sizeof(double) * 12), 0);
  EXPECT_EQ(io::read_npy(dir / "rows.npy"), Eigen::MatrixXd(m));
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(5, 0, 1);
  io::write_npy_vector(dir / "v.npy", v);
  EXPECT_EQ(io::read_npy_rows(dir / "v.npy"), RowMatrix(v)) << "a 1-D array reads as one column";
}

TEST(Values, NpyReaderNamesAMissingFileADirectoryAndAnEmptyFile) {
  pipe_test::TempDir dir;
  auto message = [](auto&& read) {
    try {
      read();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([&] { io::read_npy(dir / "none.npy"); }), (dir / "none.npy").string() + ": no such file");
  EXPECT_EQ(message([&] { io::read_npy_rows(dir.path()); }), dir.path().string() + ": is a directory, not a file");
  io::write_file_atomic(dir / "empty.npy", "");
  EXPECT_NE(message([&] { io::read_npy_rows(dir / "empty.npy"); }).find("empty.npy: not a readable .npy file: missing"),
            std::string::npos);
}

// Configuration files read through the SDK say what is wrong and where.
TEST(Values, YamlAndFileReadersNameTheFileAndTheFault) {
  const pipe_test::TempDir dir;
  auto message = [](auto&& read) {
    try {
      read();
    } catch (const pipeline::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([&] { pipeline::io::read_yaml(dir / "hand.yaml"); }), (dir / "hand.yaml").string() + ": no such file");
  EXPECT_EQ(message([&] { pipeline::io::read_file(dir.path()); }), dir.path().string() + ": is a directory, not a file");
  pipeline::io::write_file_atomic(dir / "bad.yaml", "palm:\n  width: [1, 2\n");
  EXPECT_NE(message([&] { pipeline::io::read_yaml(dir / "bad.yaml"); }).find((dir / "bad.yaml").string() + ":3:1: YAML syntax:"),
            std::string::npos)
      << message([&] { pipeline::io::read_yaml(dir / "bad.yaml"); });
  pipeline::io::write_file_atomic(dir / "good.yaml", "palm:\n  width: 0.08\n");
  EXPECT_DOUBLE_EQ(pipeline::io::read_yaml(dir / "good.yaml")["palm"]["width"].as<double>(), 0.08);
}

TEST(Values, NpyReaderRejectsTruncatedFiles) {
  pipe_test::TempDir dir;
  io::write_npy(dir / "m.npy", Eigen::MatrixXd::Ones(4, 4));
  std::string bytes = io::read_file(dir / "m.npy");
  io::write_file_atomic(dir / "cut.npy", bytes.substr(0, bytes.size() - 9));
  try {
    io::read_npy(dir / "cut.npy");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cut.npy: not a readable .npy file: truncated data"), std::string::npos) << e.what();
  }
}

// Headers fuzz_npy found (fuzz/README.md): a shape entry that is no number threw
// std::invalid_argument out of std::stoull, naming nothing; a shape whose element count overflows
// must not pass the size check and allocate for it.
TEST(Values, NpyReaderRejectsMalformedShapesNamingTheFile) {
  pipe_test::TempDir dir;
  io::write_npy(dir / "m.npy", Eigen::MatrixXd::Ones(2, 3));
  const std::string good = io::read_file(dir / "m.npy");
  auto error_with_shape = [&](const std::string& shape) {
    std::string bytes = good;
    bytes.replace(bytes.find("(2, 3)"), 6, shape);
    io::write_file_atomic(dir / "bad.npy", bytes);
    try {
      io::read_npy(dir / "bad.npy");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_with_shape("(\xcc\xd3)").find("bad.npy: not a readable .npy file: shape entry"), std::string::npos)
      << error_with_shape("(\xcc\xd3)");
  EXPECT_NE(error_with_shape("(99999999999999999999999, 3)").find("shape entry"), std::string::npos);
  EXPECT_NE(error_with_shape("(4294967296, 4294967297)").find("bad.npy: not a readable .npy file: truncated data"),
            std::string::npos)
      << error_with_shape("(4294967296, 4294967297)");
  EXPECT_NE(error_with_shape("(0, 18446744073709551615)").find("larger than a matrix can index"), std::string::npos);
  // An empty array with a vast dimension is a valid file, read at once (fuzz_npy found it looping
  // over 10^12 empty rows when the data was misaligned).
  std::string empty = npy_file("<f8", false, "", 13);  // data at offset 83: misaligned
  empty.replace(empty.find("(2, 3), }"), 21, "(1000000000000, 0), }");  // the same header length
  io::write_file_atomic(dir / "empty.npy", empty);
  const Eigen::MatrixXd none = io::read_npy(dir / "empty.npy");
  EXPECT_EQ(none.rows(), 1000000000000);
  EXPECT_EQ(none.cols(), 0);
  std::string wide = good;
  wide.replace(wide.find("<f8"), 3, "<f99999999999");
  io::write_file_atomic(dir / "wide.npy", wide);
  EXPECT_THROW(io::read_npy(dir / "wide.npy"), Error);
}

TEST(Values, CsvRoundTripWithTextAndNumbers) {
  pipe_test::TempDir dir;
  Table t;
  t.add("stage", std::vector<std::string>{"a", "b,c", "say \"hi\""}).add("seconds", std::vector<double>{0.1, 1e-300, -2});
  io::write_csv(dir / "t.csv", t);
  Table back = io::read_csv(dir / "t.csv");
  EXPECT_EQ(back.strings("stage"), t.strings("stage"));
  EXPECT_EQ(back.numbers("seconds"), t.numbers("seconds"));
  io::write_file_atomic(dir / "bad.csv", "a,b\n1,2\n3\n");
  try {
    io::read_csv(dir / "bad.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3: 1 fields, the header has 2"), std::string::npos) << e.what();
  }
}

// A text column of numerals (a bottle named "1") came back from the cache as numbers, so a
// cached table's columns differed in kind from the one the stage made (found by the seed
// sweep's aggregation). Text that reads as a number is now quoted, and the codec reads a quoted
// column as text; a file of another tool that quotes its numbers still reads them as numbers.
TEST(Values, TableCodecKeepsTextOfNumeralsTextAndEmptyCellsRows) {
  HostRegistry registry;
  pipe_test::TempDir dir;
  Table t;
  t.add("bottle", std::vector<std::string>{"1", "2", "1e3"}).add("rate", std::vector<double>{0.5, 1, 0.25});
  write_value(t, *registry.value_type("Table"), dir / "t.csv");
  EXPECT_EQ(io::read_file(dir / "t.csv"), "bottle,rate\n\"1\",0.5\n\"2\",1\n\"1e3\",0.25\n");
  auto back = std::dynamic_pointer_cast<const Table>(read_value(dir / "t.csv", "Table", registry));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->strings("bottle"), t.strings("bottle"));
  EXPECT_EQ(back->numbers("rate"), t.numbers("rate"));

  Table single;
  single.add("note", std::vector<std::string>{"", "a", ""});
  write_value(single, *registry.value_type("Table"), dir / "s.csv");
  auto single_back = std::dynamic_pointer_cast<const Table>(read_value(dir / "s.csv", "Table", registry));
  ASSERT_TRUE(single_back);
  EXPECT_EQ(single_back->strings("note"), single.strings("note"));

  io::write_file_atomic(dir / "other.csv", "\"x\",\"y\"\n\"1\",\"2.5\"\n");
  EXPECT_EQ(io::read_csv(dir / "other.csv").numbers("y"), std::vector<double>{2.5});
}

TEST(Values, DistributionIsAPlainJsonObject) {
  HostRegistry registry;
  pipe_test::TempDir dir;
  Distribution d({{"grasp", 0.75}, {"push", 0.25}});
  write_value(d, *registry.value_type("Distribution"), dir / "n.json");
  EXPECT_EQ(io::read_json(dir / "n.json"), nlohmann::json::parse(R"({"grasp": 0.75, "push": 0.25})"));
  auto back = std::dynamic_pointer_cast<const Distribution>(read_value(dir / "n.json", "Distribution", registry));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->probabilities, d.probabilities);
  EXPECT_EQ(back->argmax(), "grasp");
}

// fuzz_value_codecs found a TetMesh whose tets.npy held NaN: casting it to int was undefined
// behaviour. Integer arrays of every vocabulary codec are now checked entry by entry.
TEST(Values, IntegerArraysOfCodecsRefuseNanAndOutOfRangeEntries) {
  HostRegistry registry;
  pipe_test::TempDir dir;
  TetMesh mesh;
  mesh.name = "tet";
  mesh.vertices = Eigen::MatrixX3d::Identity(4, 3);
  mesh.tets = Eigen::MatrixX4i(1, 4);
  mesh.tets << 0, 1, 2, 3;
  mesh.boundary_faces = Eigen::MatrixX3i::Zero(0, 3);
  write_value(mesh, *registry.value_type("TetMesh"), dir / "mesh");
  for (const double bad : {std::nan(""), 1e12, 0.5}) {
    Eigen::MatrixXd tets(1, 4);
    tets << 0, 1, 2, bad;
    io::write_npy(dir / "mesh" / "tets.npy", tets);
    try {
      read_value(dir / "mesh", "TetMesh", registry);
      ADD_FAILURE() << "no error for " << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("tets.npy: row 0 column 3 is not an integer"), std::string::npos) << e.what();
    }
  }
}

// fuzz_value_codecs found a TrialRecords seed written as 1.01e20: nlohmann parses a number too
// long for 64 bits as floating point, and get<uint64_t>() cast it, undefined behaviour (UBSan).
// Every integer field of the vocabulary's JSON now must hold an integer within its type's range.
TEST(Values, IntegerFieldsOfCodecsRefuseNumbersOutsideTheirType) {
  HostRegistry registry;
  pipe_test::TempDir dir;
  TrialRecords records;
  TrialRecord r;
  r.bottle = "mirroring/1";
  r.method = "mirroring";
  r.seed = 17790331858660979032ull;  // above int64's range: an unsigned JSON integer
  records.trials = {r};
  const std::filesystem::path file = dir / "trials.json";
  write_value(records, *registry.value_type("TrialRecords"), file);
  const auto read = std::dynamic_pointer_cast<const TrialRecords>(read_value(file, "TrialRecords", registry));
  ASSERT_TRUE(read);
  EXPECT_EQ(read->trials.at(0).seed, r.seed);
  const nlohmann::json good = io::read_json(file);
  for (const auto& [field, bad] : std::vector<std::pair<std::string, nlohmann::json>>{
           {"seed", 1.01237e20}, {"seed", -1}, {"seed", 2.5}, {"index", 1e20}, {"index", 4294967296ll}}) {
    nlohmann::json j = good;
    j.at("trials").at(0)[field] = bad;
    io::write_json(file, j);
    try {
      read_value(file, "TrialRecords", registry);
      ADD_FAILURE() << "no error for " << field << " = " << bad.dump();
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(file.string() + ": ", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find("holds " + bad.dump() + ", not an integer within the range of its type"),
                std::string::npos)
          << e.what();
    }
  }
}

// fuzz_value_codecs found JSON of the wrong shape escaping as nlohmann::json::type_error, whose
// message names neither the file nor the value: a GloveStreams index.json with a number for a
// recording's prefix, and a sidecar with a number for the type.
TEST(Values, JsonOfTheWrongShapeIsAnErrorNamingTheFile) {
  HostRegistry registry;
  pipe_test::TempDir dir;
  const std::filesystem::path streams = dir / "streams";
  std::filesystem::create_directories(streams);
  const nlohmann::json recording = {{"id", "r"}, {"prefix", 7}};
  io::write_json(streams / "index.json", {{"type", "GloveStreams"}, {"recordings", nlohmann::json::array({recording})}});
  try {
    read_value(streams, "GloveStreams", registry);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(streams.string() + ": not a readable GloveStreams: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("type must be string"), std::string::npos) << e.what();
  }
  write_value(Matrix(Eigen::MatrixXd::Zero(1, 1)), *registry.value_type("Matrix"), dir / "m.npy");
  io::write_json(dir / "m.npy.meta.json", {{"type", 1}, {"format_version", 1}});
  try {
    read_value(dir / "m.npy", "Matrix", registry);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("m.npy.meta.json: 'type' must be a string"), std::string::npos) << e.what();
  }
}

TEST(Values, ReaderRefusesUnknownFormatVersionsNamingBoth) {
  HostRegistry registry;
  pipe_test::TempDir dir;
  write_value(Matrix(Eigen::MatrixXd::Zero(1, 1)), *registry.value_type("Matrix"), dir / "m.npy");
  io::write_json(dir / "m.npy.meta.json", {{"type", "Matrix"}, {"format_version", 7}});
  try {
    read_value(dir / "m.npy", "Matrix", registry);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("written in Matrix format version 7; this pipe reads versions 1 to 1"), std::string::npos)
        << e.what();
  }
  io::write_json(dir / "m.npy.meta.json", {{"type", "Table"}, {"format_version", 1}});
  EXPECT_THROW(read_value(dir / "m.npy", "Matrix", registry), Error);
}

TEST(Values, FilesFromOtherToolsReadWithoutSidecar) {
  HostRegistry registry;
  pipe_test::TempDir dir;
  io::write_npy(dir / "from_numpy.npy", Eigen::MatrixXd::Identity(2, 2));
  auto m = std::dynamic_pointer_cast<const Matrix>(read_value(dir / "from_numpy.npy", "Matrix", registry));
  ASSERT_TRUE(m);
  EXPECT_EQ(m->data, Eigen::MatrixXd::Identity(2, 2));
}

#include "vdrrAngiogramSequenceRenderer.h"

#include "vdrrAngiogramTestViews.h"
#include "vdrrInputError.h"
#include "vdrrSceneJson.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace
{

vdrr::AngiogramSettings
SmallRun(unsigned frames)
{
  vdrr::AngiogramSettings settings = vdrr::test::WaterSlabSettings();
  settings.sequence.frames = frames;
  settings.sequence.frameRate = 2;
  settings.sequence.motion = true;
  return settings;
}

template<typename TImage>
bool
SamePixels(const TImage * a, const TImage * b)
{
  const std::size_t n = a->GetLargestPossibleRegion().GetNumberOfPixels();
  return n == b->GetLargestPossibleRegion().GetNumberOfPixels() &&
         std::equal(a->GetBufferPointer(), a->GetBufferPointer() + n, b->GetBufferPointer());
}

} // namespace

TEST(AngiogramSequenceRenderer, ARunHoldsTheFirstFramesExposureAndTheFullestFramesWindow)
{
  const auto geometry = vdrr::test::CoronaryViews(48, 3.0);
  const vdrr::AngiogramSequenceRenderer pipeline(SmallRun(3), geometry);
  const vdrr::AngiogramSequence sequence = pipeline.Render(vdrr::test::Coronaries());
  ASSERT_FALSE(sequence.still);
  ASSERT_EQ(sequence.frames.size(), 3u);
  ASSERT_EQ(sequence.held.size(), 2u);
  for (unsigned v = 0; v < 2; ++v)
  {
    std::size_t fullest = 0;
    for (std::size_t f = 0; f < sequence.frames.size(); ++f)
    {
      const auto & frame = sequence.frames[f];
      EXPECT_DOUBLE_EQ(frame.time, f / 2.0);
      ASSERT_EQ(frame.images.size(), 2u);
      ASSERT_EQ(frame.labels.size(), 2u);
      // Every frame is shown with the held settings.
      EXPECT_EQ(frame.images[v].photonsPerPixel, sequence.held[v].photonsPerPixel);
      ASSERT_TRUE(sequence.held[v].window);
      if (frame.iodineSum[v] > sequence.frames[fullest].iodineSum[v])
      {
        fullest = f;
      }
    }
    // The exposure is the first frame's, as the exposure control sets it.
    const auto first = pipeline.Display(sequence.frames[0], v, pipeline.Settings().seed + v);
    EXPECT_EQ(sequence.held[v].photonsPerPixel, first.photonsPerPixel);
    // The window is the one the fullest frame gets from the percentiles at that exposure.
    vdrr::AngiogramDisplaySettings exposure;
    exposure.photonsPerPixel = sequence.held[v].photonsPerPixel;
    const auto shown =
      pipeline.Display(sequence.frames[fullest], v, pipeline.Settings().seed + 1000 * fullest + v, exposure);
    EXPECT_EQ(*sequence.held[v].window, shown.window);
  }
  // The bolus arrives: iodine grows from the first frame.
  EXPECT_GT(sequence.frames[2].iodineSum[0], sequence.frames[0].iodineSum[0]);
}

// A streamed run is the held run, frame for frame and pixel for pixel, and keeps no frame.
TEST(AngiogramSequenceRenderer, AStreamedRunIsTheHeldRunBitForBit)
{
  const auto geometry = vdrr::test::CoronaryViews(48, 3.0);
  const vdrr::AngiogramSequenceRenderer pipeline(SmallRun(4), geometry);
  const vdrr::AngiogramSequence held = pipeline.Render(vdrr::test::Coronaries());
  std::vector<unsigned> order;
  const vdrr::AngiogramSequence streamed = pipeline.RenderStreaming(
    vdrr::test::Coronaries(),
    [&](unsigned f, vdrr::AngiogramSequenceFrame && frame)
    {
      order.push_back(f);
      ASSERT_LT(f, held.frames.size());
      const auto & expected = held.frames[f];
      EXPECT_EQ(frame.time, expected.time);
      EXPECT_EQ(frame.iodineSum, expected.iodineSum);
      ASSERT_EQ(frame.images.size(), expected.images.size());
      ASSERT_EQ(frame.labels.size(), expected.labels.size());
      for (std::size_t v = 0; v < frame.images.size(); ++v)
      {
        EXPECT_TRUE(SamePixels(frame.images[v].image.GetPointer(), expected.images[v].image.GetPointer()))
          << f << " " << v;
        EXPECT_TRUE(SamePixels(frame.labels[v].labels.GetPointer(), expected.labels[v].labels.GetPointer())) << f;
      }
      EXPECT_TRUE(SamePixels(frame.rendered.iodine.GetPointer(), expected.rendered.iodine.GetPointer())) << f;
    });
  EXPECT_EQ(order, (std::vector<unsigned> { 0, 1, 2, 3 }));
  ASSERT_EQ(streamed.held.size(), held.held.size());
  for (std::size_t v = 0; v < held.held.size(); ++v)
  {
    EXPECT_EQ(streamed.held[v].photonsPerPixel, held.held[v].photonsPerPixel);
    EXPECT_EQ(*streamed.held[v].window, *held.held[v].window);
  }
  // What is returned is the summary frames.csv needs, without images.
  ASSERT_EQ(streamed.frames.size(), 4u);
  for (std::size_t f = 0; f < 4; ++f)
  {
    EXPECT_TRUE(streamed.frames[f].images.empty());
    EXPECT_FALSE(streamed.frames[f].rendered.iodine);
    EXPECT_EQ(streamed.frames[f].iodineSum, held.frames[f].iodineSum);
    EXPECT_EQ(streamed.frames[f].contraction, held.frames[f].contraction);
  }
}

TEST(AngiogramSequenceRenderer, ARunOfBlankFramesRendersAsABlankStillFrameDoes)
{
  // Hardly a quantum per pixel: every frame is blank, so the window held from the fullest frame is
  // one level. The run renders (every frame the flat grey a blank still frame shows) instead of
  // refusing the window it took itself.
  vdrr::AngiogramSettings settings = SmallRun(2);
  settings.imaging.detectorQuanta = 1e-9;
  const auto geometry = vdrr::test::CoronaryViews(48, 3.0);
  const vdrr::AngiogramSequenceRenderer pipeline(settings, geometry);
  const vdrr::AngiogramSequence sequence = pipeline.Render(vdrr::test::Coronaries());
  ASSERT_EQ(sequence.frames.size(), 2u);
  settings.sequence.frames = 0;
  const vdrr::AngiogramSequence still =
    vdrr::AngiogramSequenceRenderer(settings, geometry).Render(vdrr::test::Coronaries());
  const auto * flat = still.frames[0].images[0].image.GetPointer();
  for (unsigned v = 0; v < 2; ++v)
  {
    ASSERT_TRUE(sequence.held[v].window);
    EXPECT_EQ((*sequence.held[v].window)[0], (*sequence.held[v].window)[1]);
    for (const auto & frame : sequence.frames)
    {
      EXPECT_TRUE(SamePixels(frame.images[v].image.GetPointer(), flat));
    }
  }
}

TEST(AngiogramSequenceRenderer, AStillFrameIsTheFilledTreeWithItsLabels)
{
  vdrr::AngiogramSettings settings = SmallRun(0);
  const auto geometry = vdrr::test::CoronaryViews(48, 3.0);
  const vdrr::AngiogramSequenceRenderer pipeline(settings, geometry);
  const auto scene = vdrr::test::Coronaries();
  const vdrr::AngiogramSequence sequence = pipeline.Render(scene);
  ASSERT_TRUE(sequence.still);
  ASSERT_EQ(sequence.frames.size(), 1u);
  const auto & frame = sequence.frames[0];
  // The building blocks give the same frame: fill, render, display view v with seed + v.
  const auto again = pipeline.RenderFrame(pipeline.FilledVessels(scene));
  EXPECT_TRUE(SamePixels(frame.rendered.iodine.GetPointer(), again.rendered.iodine.GetPointer()));
  EXPECT_FALSE(frame.rendered.labels); // split into per-view labels
  for (unsigned v = 0; v < 2; ++v)
  {
    const auto shown = pipeline.Display(again, v, settings.seed + v);
    EXPECT_TRUE(SamePixels(frame.images[v].image.GetPointer(), shown.image.GetPointer()));
    EXPECT_EQ(sequence.held[v].window, shown.window);
    const auto & labels = frame.labels[v];
    const std::size_t n = 48 * 48;
    std::size_t vessel = 0;
    // Labels 1 .. N are the N vessel cylinders; the catheter's come after them where it is the
    // nearer first hit, and the mask is the vessels' whatever lies in front.
    const std::size_t vessels = scene.NumberOfCylinders();
    for (std::size_t i = 0; i < n; ++i)
    {
      const bool onVessel = labels.mask->GetBufferPointer()[i] == 255;
      const unsigned short label = labels.labels->GetBufferPointer()[i];
      vessel += onVessel ? 1 : 0;
      if (label > 0 && label <= vessels)
      {
        EXPECT_TRUE(onVessel) << i;
      }
      if (label == 0)
      {
        EXPECT_FALSE(onVessel) << i;
      }
      EXPECT_EQ(label > 0, labels.depth->GetBufferPointer()[i] > 0) << i;
    }
    EXPECT_GT(vessel, 20u);
    EXPECT_FALSE(labels.centrelines.empty());
  }
}

// The export's mask: under it the displayed frame is black (the border) or the mask's grey level (outside
// the round mask), and the label maps hold nothing;
// elsewhere frame and labels are those of the unmasked run, pixel for pixel.
TEST(AngiogramSequenceRenderer, TheExportMaskBlackensTheFrameAndItsLabels)
{
  vdrr::AngiogramSettings settings = SmallRun(0);
  const auto geometry = vdrr::test::CoronaryViews(48, 3.0);
  const auto scene = vdrr::test::Coronaries();
  const vdrr::AngiogramSequence plain = vdrr::AngiogramSequenceRenderer(settings, geometry).Render(scene);
  settings.imaging.exportMask.roundDiameter = 0.8;
  settings.imaging.exportMask.borderPixels = 2.7; // two rows and columns
  settings.imaging.exportMask.roundLevel = 0.5;   // outside the round mask: mid grey; the border black
  const vdrr::AngiogramSequence masked = vdrr::AngiogramSequenceRenderer(settings, geometry).Render(scene);
  std::size_t under = 0;
  std::size_t vesselsHidden = 0;
  for (unsigned v = 0; v < 2; ++v)
  {
    const auto & a = plain.frames[0];
    const auto & b = masked.frames[0];
    for (std::size_t j = 0; j < 48; ++j)
    {
      for (std::size_t i = 0; i < 48; ++i)
      {
        const std::size_t k = j * 48 + i;
        const bool hidden = settings.imaging.exportMask.Masked(i, j, 48, 48);
        EXPECT_EQ(hidden, i < 2 || j < 2 || i >= 46 || j >= 46 || std::hypot(i + 0.5 - 24, j + 0.5 - 24) > 0.4 * 48)
          << i << ", " << j;
        under += hidden ? 1 : 0;
        vesselsHidden += hidden && a.labels[v].mask->GetBufferPointer()[k] ? 1 : 0;
        const unsigned char shown = b.images[v].image->GetBufferPointer()[k];
        if (hidden)
        {
          EXPECT_EQ(shown, settings.imaging.exportMask.InBorder(i, j, 48, 48) ? 0 : 128) << i << ", " << j;
          EXPECT_EQ(b.labels[v].mask->GetBufferPointer()[k], 0);
          EXPECT_EQ(b.labels[v].labels->GetBufferPointer()[k], 0);
          EXPECT_EQ(b.labels[v].segments->GetBufferPointer()[k], 0);
        }
        else
        {
          EXPECT_EQ(shown, a.images[v].image->GetBufferPointer()[k]) << k;
          EXPECT_EQ(b.labels[v].labels->GetBufferPointer()[k], a.labels[v].labels->GetBufferPointer()[k]);
        }
      }
    }
  }
  EXPECT_GT(under, 2 * 48u * 8u);
  EXPECT_GT(vesselsHidden, 0u);
  settings.imaging.exportMask.roundDiameter = 0.3;
  EXPECT_THROW(vdrr::AngiogramSequenceRenderer(settings, geometry), vdrr::InputError);
}

TEST(AngiogramSequenceRenderer, TheMaskKeepsThePixelsWithEnoughIodine)
{
  vdrr::AngiogramSettings settings = SmallRun(0);
  const auto geometry = vdrr::test::CoronaryViews(48, 3.0);
  const auto scene = vdrr::test::Coronaries();
  const vdrr::AngiogramSequence all = vdrr::AngiogramSequenceRenderer(settings, geometry).Render(scene);
  settings.maskMinIodine = 30; // mg/cm²: 1 mm of lumen at 300 mg/ml
  const vdrr::AngiogramSequence seen = vdrr::AngiogramSequenceRenderer(settings, geometry).Render(scene);
  std::size_t kept = 0;
  std::size_t dropped = 0;
  for (unsigned v = 0; v < 2; ++v)
  {
    const auto & a = all.frames[0];
    const auto & b = seen.frames[0];
    const float * iodine = a.rendered.iodine->GetBufferPointer() + v * 48 * 48;
    EXPECT_TRUE(SamePixels(a.images[v].image.GetPointer(), b.images[v].image.GetPointer()));
    EXPECT_TRUE(SamePixels(a.labels[v].labels.GetPointer(), b.labels[v].labels.GetPointer()));
    for (std::size_t k = 0; k < 48 * 48; ++k)
    {
      const bool lumen = a.labels[v].mask->GetBufferPointer()[k] == 255;
      const bool enough = iodine[k] >= 0.03f;
      EXPECT_EQ(b.labels[v].mask->GetBufferPointer()[k], lumen && enough ? 255 : 0) << k;
      EXPECT_EQ(b.labels[v].segments->GetBufferPointer()[k], enough ? a.labels[v].segments->GetBufferPointer()[k] : 0);
      kept += lumen && enough ? 1 : 0;
      dropped += lumen && !enough ? 1 : 0;
    }
  }
  EXPECT_GT(kept, 20u);
  EXPECT_GT(dropped, 5u);
  settings.maskMinIodine = -1;
  EXPECT_THROW(vdrr::AngiogramSequenceRenderer(settings, geometry), vdrr::InputError);
  settings.maskMinIodine = std::nan("");
  EXPECT_THROW(vdrr::AngiogramSequenceRenderer(settings, geometry), vdrr::InputError);
}

TEST(AngiogramSequenceRenderer, WithoutLabelsGivesNone)
{
  vdrr::AngiogramSettings settings = SmallRun(0);
  settings.labels = false;
  const vdrr::AngiogramSequenceRenderer pipeline(settings, vdrr::test::CoronaryViews(32, 4.0));
  const auto sequence = pipeline.Render(vdrr::test::Coronaries());
  EXPECT_TRUE(sequence.frames[0].labels.empty());
  EXPECT_EQ(sequence.frames[0].images.size(), 2u);
}

TEST(AngiogramSequenceRenderer, RefusesImpossibleSettingsBeforeAnyWork)
{
  vdrr::AngiogramSettings settings = SmallRun(2);
  settings.sequence.frameRate = -1;
  EXPECT_THROW(vdrr::AngiogramSequenceRenderer(settings, vdrr::test::CoronaryViews(32, 4.0)), vdrr::InputError);
  settings = SmallRun(0);
  settings.imaging.gamma = 0;
  EXPECT_THROW(vdrr::AngiogramSequenceRenderer(settings, vdrr::test::CoronaryViews(32, 4.0)), vdrr::InputError);
}

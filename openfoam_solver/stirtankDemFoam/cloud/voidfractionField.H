/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::voidfractionField

Description
    The fluid's void fraction built from the beads each coupling step: the
    run-time selected model spreads each bead's volume over cells, cells
    smaller than a bead pass on what they cannot hold (packingLimiter), then
    the optional smoothing and the lower bound. Keeps the raw minimum (after
    the cap, before smoothing and the bound) that the stability check
    judges.

    Inserted and removed beads: a bead LIGGGHTS inserts during a coupling
    step did not move in from anywhere, so it displaces no fluid; one deleted
    (an outlet, a region) did not move away. Their volume must not enter
    continuity's d(eps)/dt, else one batch is a volume source of its whole
    solid volume in one step (Courant spikes, pressure blow-up). So the
    old-time eps is shifted by exactly the new (removed) beads' share of
    eps: d(eps)/dt then carries only the motion of beads that were there at
    both ends of the step. Chosen over ramping a new bead's volume in over a
    few steps because it is exact in one step, has no tuning and leaves the
    drag and eps of the new bead right at once. LIGGGHTS gives an inserted
    bead a tag above every earlier one, so a bead is new when its tag is
    above the last step's largest; beads are known to be removed when fewer
    are in than were plus the new ones, and only then does every rank learn
    which tags are still in.

    Each rank spreads the beads it holds. Part of a bead near the edge of
    its cells may lie in another rank's cells: the model names each such
    piece with the processor face it lies beyond, the rank across gets the
    piece and that face, adds the piece to its cell (a walk from the face)
    and says how much it placed, so a model that returns what it could not
    place to the centre cell returns exactly the rest.

\*---------------------------------------------------------------------------*/

#ifndef voidfractionField_H
#define voidfractionField_H

#include "volFields.H"
#include "demExchange.H"
#include "voidFractionModel.H"
#include "fieldSmoother.H"
#include "packingLimiter.H"

namespace Foam
{

class voidfractionField
{
    const fvMesh& mesh_;
    volScalarField& voidfraction_;
    const scalar voidfractionMin_;
    autoPtr<voidFractionModel> model_;
    const fieldSmoother& smoother_;
    //- Caps each cell's solid fraction, passing the excess on (small cells)
    packingLimiter packing_;

    const particleLocator& locator_;

    // The last coupling step's beads, for insertion and removal: the largest
    // tag, how many were in (all ranks), and those held here
    label lastMaxTag_;
    label nPresentPrev_;
    List<point> xPrev_;
    scalarList rPrev_;
    labelList cellsPrev_;
    labelList tagsPrev_;
    label nInserted_;
    label nRemoved_;

    scalar rawMin_;
    label rawMinCell_;
    scalar min_;

    //- Solid volume per cell of beads held here (centre in local cell
    //  cells[k]), with the parts of them that lie in other ranks' cells
    //  added there and the parts of theirs that lie here
    //- Other ranks' pieces beyond their processor faces into solid, each
    //  found by a walk from this side of the face it crossed; per rank, the
    //  (bead, volume placed) replies
    List<DynamicList<scalar>> placeTheirPieces
    (
        const List<scalarList>& theirs,
        scalarField& solid
    ) const;

    tmp<scalarField> solidVolume
    (
        const UList<point>& x,
        const UList<scalar>& r,
        const labelList& cells
    ) const;

    //- Capped per cell, smoothed and bounded, exactly as the fluid sees it
    tmp<scalarField> voidfractionOf(const scalarField& solidVolume) const;

    //- ... of a solid volume already capped (packingLimiter)
    tmp<scalarField> voidfractionOfCapped(const scalarField& capped) const;

    //- Shift the old time(s) by shift, within the bounds
    void shiftOldTime(const scalarField& shift);

public:

    voidfractionField
    (
        const dictionary& dict,
        const particleLocator& locator,
        const fieldSmoother& smoother,
        volScalarField& voidfraction
    );

    //- The void fraction of the beads in cells; with shiftOldTime the beads
    //  inserted or removed since the last call leave d(eps)/dt alone
    void update
    (
        const demExchange& beads,
        const labelList& cells,
        bool shiftOldTime
    );

    //- A run resumed from a checkpoint: its beads (tags up to maxTag) were
    //  in at the old time, so a later tag is an insertion (call after
    //  pulling, before update)
    void presentAtCheckpoint(const demExchange& beads, label maxTag);

    //- A fresh start: no d(eps)/dt from the initial eps = 1
    void startFromCurrent();

    //- The field the fluid solves with
    const volScalarField& field() const { return voidfraction_; }
    scalar voidfractionMin() const { return voidfractionMin_; }
    //- Minimum after the cap, before smoothing and the lower bound
    scalar rawMin() const { return rawMin_; }
    label rawMinCell() const { return rawMinCell_; }
    //- Minimum as the fluid sees it
    scalar fluidMin() const { return min_; }
    //- Beads that appeared (disappeared) since the last update
    label nInserted() const { return nInserted_; }
    label nRemoved() const { return nRemoved_; }
};

} // namespace Foam

#endif

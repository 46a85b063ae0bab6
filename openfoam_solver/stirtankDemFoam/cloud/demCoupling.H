/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::demCoupling

Description
    One coupling step, CFDEM-style, in the order the physics needs it, each
    part its own class:
      1. LIGGGHTS advances N = deltaT/demTimeStep steps with last step's
         forces, inserting the batches due (insertionSchedule)
      2. pull x, v, radius of the atoms this rank's LIGGGHTS holds, and
         omega only if a model reads spin or spin coupling is on
         (demExchange)
      3. locate the beads, last cell first, handing those in another
         rank's cells to it (particleCells)
      4. void fraction: model, cap, optional smoothing, lower bound, and the
         old time shifted for inserted beads (voidfractionField)
      5. drag and the other forces, the fluid's exchange fields
         (momentumExchange)
      6. push the bead forces (and torques) back, to the rank whose atom
         each bead is (demExchange)
    The fluid then solves with -Ksl U implicit. Each rank handles the beads
    in its cells; none loops over all beads.

    Reads constant/couplingProperties; keeps the figures the stability
    checks need (raw minimum void fraction, lost and non-finite beads) and
    writes them with the phase times to the coupling log.

\*---------------------------------------------------------------------------*/

#ifndef demCoupling_H
#define demCoupling_H

#include "fvCFD.H"
#include "IOdictionary.H"
#include "liggghtsBridge.H"
#include "demExchange.H"
#include "insertionSchedule.H"
#include "vansForm.H"
#include "couplingLog.H"
#include "particleLocator.H"
#include "particleCells.H"
#include "voidfractionField.H"
#include "momentumExchange.H"
#include "fieldSmoother.H"

namespace Foam
{

class demCoupling
{
    const fvMesh& mesh_;
    const vansForm form_;
    const scalar rhoF_;
    label demSteps_;

    bool initialisedMPI_;
    MPI_Comm demComm_;
    autoPtr<stirtank::LiggghtsBridge> dem_;

    particleLocator locator_;
    particleCells cells_;
    fieldSmoother smoother_;
    voidfractionField voidfraction_;
    momentumExchange momentum_;
    autoPtr<demExchange> beads_;
    //- The insertion batches still to come (a LIGGGHTS fix each)
    autoPtr<insertionSchedule> insertion_;

    bool firstStep_;
    //- A run continued from a checkpoint: the void fraction read back is
    //  the last step's (the old time of the first step), and the beads with
    //  a tag up to checkpointMaxTag_ were in before it
    const bool resumed_;
    label checkpointMaxTag_;
    //- Wall time spent per phase of the coupling step [s]
    phaseTimes times_;
    autoPtr<couplingLog> log_;

    //- Start LIGGGHTS in this MPI job on a communicator of its own
    void startDem(const dictionary& dict);

    //- Advance LIGGGHTS n steps, inserting the batches due in them
    void runDem(label n);

public:

    demCoupling
    (
        const IOdictionary& dict,
        const volVectorField& U,
        const surfaceScalarField& phi,
        const volScalarField& p,
        volScalarField& voidfraction,
        const MRFZoneList& MRF,
        const vector& g,
        const scalar rhoF,
        const scalar muF
    );

    ~demCoupling();

    //- Carry out one coupling step (call after ++runTime)
    void evolve();

    //- Append this step's figures (and the fluid's) to the coupling log
    void writeLog(const scalar courant, const scalar fluidSeconds) const;

    //- Write a LIGGGHTS restart file beside the fluid's time folder, and
    //  the force models' per-bead state (Basset history) beside it
    void writeRestart(const fileName& file);

    // Exchange fields for the fluid, kinematic (divided by rhoF)
    const volScalarField& Ksl() const { return momentum_.Ksl(); }
    const volVectorField& KslUs() const { return momentum_.KslUs(); }
    const volVectorField& fReaction() const { return momentum_.fReaction(); }

    vansForm form() const { return form_; }
    label demSteps() const { return demSteps_; }
    label nParticles() const { return cells_.nParticles(); }
    label nLost() const { return cells_.nLost(); }
    label nNonFinite() const { return cells_.nNonFinite(); }
    //- Beads that appeared (disappeared) in this coupling step
    label nInserted() const { return voidfraction_.nInserted(); }
    label nRemoved() const { return voidfraction_.nRemoved(); }
    scalar rawMinVoidfraction() const { return voidfraction_.rawMin(); }
    label rawMinCell() const { return voidfraction_.rawMinCell(); }
    scalar voidfractionMin() const { return voidfraction_.voidfractionMin(); }
    const phaseTimes& times() const { return times_; }
};

} // namespace Foam

#endif

/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::demCoupling

Description
    One coupling step, CFDEM-style, in the order the physics needs it:
      1. LIGGGHTS advances N = deltaT/demTimeStep steps with last step's forces
      2. pull x, v, radius (omega only if a model reads spin or spin
         coupling is on)
      3. locate particles (last cell first)
      4. void fraction (model, optional smoothing, lower bound)
      5. drag (implicit coefficient K) and the other forces (explicit);
         with spinCoupling, the rotational drag torque pi muF dp^3
         (0.5 curl U - omega) (Stokes; thesis section 5.2.2)
      6. exchange fields for the fluid (Ksl, Ksl*Us, explicit reaction)
      7. push the particle forces back (and torques, with spinCoupling)
    The fluid then solves with -Ksl U implicit, so dense or fine cases stay
    stable. Each rank sees every particle and handles those in its cells.

    Reads constant/couplingProperties; keeps the figures the stability
    checks need (raw minimum void fraction, lost and non-finite particles).

    Momentum bookkeeping: the coupling log holds, at the same fluid velocity
    (the one the particles saw), the sum over particles of every force whose
    reaction the VANS form gives the fluid (drag and the reacting models)
    and the sum over cells of the fluid's source, rhoF V (KslUs - Ksl U +
    fReaction); the two cancel to round-off (without smoothing, which
    spreads Ksl and KslUs separately). The fluid then solves with Ksl U
    implicit, so over a step it takes -K (U_new - v) against the particles'
    K (U_old - v): a difference of order K dU, the price of the implicit
    drag's stability, logged as sumFluidSolved (the source at U_new).

    forceLog N writes postProcessing/particleForces.dat: per step, for
    atom ids 1..N, what the particle saw and each model's force.

    Inserted and removed particles: a particle LIGGGHTS inserts during a
    coupling step did not move in from anywhere, so it displaces no fluid;
    one deleted (an outlet, a region) did not move away. Their volume must
    not enter continuity's d(eps)/dt, else one batch is a volume source of
    its whole solid volume in one step (Courant spikes, pressure blow-up).
    So the old-time eps is shifted by exactly the new (removed) particles'
    share of eps: d(eps)/dt then carries only the motion of particles that
    were there at both ends of the step. Chosen over ramping a new
    particle's volume in over a few steps because it is exact in one step,
    has no tuning and leaves the drag and eps of the new particle right at
    once. Particles are told apart by atom id (tag), present or not at the
    previous coupling step.

\*---------------------------------------------------------------------------*/

#ifndef demCoupling_H
#define demCoupling_H

#include "fvCFD.H"
#include "IOdictionary.H"
#include "OFstream.H"
#include "liggghtsBridge.H"
#include "insertionSchedule.H"
#include "vansForm.H"
#include "couplingLog.H"
#include "particleLocator.H"
#include "couplingFields.H"
#include "dragModel.H"
#include "voidFractionModel.H"
#include "forceModel.H"
#include "fieldSmoother.H"
#include "packingLimiter.H"

namespace Foam
{

class demCoupling
{

    const fvMesh& mesh_;
    const IOdictionary& dict_;
    const vansForm form_;
    const bool implicitParticles_;
    //- dragVelocity flux: particles see the velocity rebuilt from the face
    //  fluxes and the fluid a deferred correction to match (sharp eps jumps
    //  on hex meshes, e.g. a bed surface); cell (default): the cell U, the
    //  robust choice on tetrahedral meshes
    const bool fluxVelocity_;
    const scalar rhoF_;
    const scalar muF_;
    const scalar voidfractionMin_;
    label demSteps_;

    autoPtr<stirtank::LiggghtsBridge> dem_;
    particleLocator locator_;
    couplingFields fields_;
    autoPtr<dragModel> drag_;
    autoPtr<voidFractionModel> voidFraction_;
    PtrList<forceModel> forces_;
    List<bool> reacts_;
    bool needsOmega_;
    //- Rotational drag torque on the particles (LIGGGHTS transfer_torque)
    const bool spinCoupling_;
    bool needsAcceleration_;
    //- Atom ids 1..forceLog_ go to particleForces.dat (0: none)
    const label forceLog_;
    bool initialisedMPI_;
    MPI_Comm demComm_;
    autoPtr<fieldSmoother> smoother_;

    //- Caps each cell's solid fraction, passing the excess on (small cells)
    autoPtr<packingLimiter> packing_;

    volScalarField& voidfraction_;
    volScalarField Ksl_;
    volVectorField KslUs_;
    volVectorField fReaction_;

    // Exchange arrays, [maxTag][width], owned by LIGGGHTS' allocator
    int nAlloc_;
    double** x_;
    double** v_;
    double** r_;
    double** omega_;
    double** fPush_;
    double** KPush_;
    double** ufPush_;
    double** torquePush_;
    // Previous coupling step's velocity per tag (only for dv/dt models)
    List<vector> vPrev_;
    boolList vPrevValid_;
    labelList cells_;
    // Last coupling step's particles by tag, for insertion/removal
    boolList present_;
    List<point> xPrev_;
    scalarList rPrev_;
    labelList cellsPrev_;
    label nInserted_;
    label nRemoved_;

    // What the checks read, refreshed every step (global values)
    label nParticles_;
    label nLost_;
    label nNonFinite_;
    scalar rawMinVoidfraction_;
    label rawMinCell_;
    scalar minVoidfraction_;
    bool firstStep_;
    //- A run continued from a checkpoint: the void fraction read back is
    //  the last step's (the old time of the first step), and the beads with
    //  a tag up to checkpointMaxTag_ were in before it
    bool resumed_;
    label checkpointMaxTag_;
    //- The insertion batches still to come (a LIGGGHTS fix each)
    autoPtr<insertionSchedule> insertion_;
    vector sumForce_;
    vector sumReacting_;
    vector sumFluidSource_;
    //- Wall time spent per phase of the coupling step [s]
    phaseTimes times_;

    autoPtr<couplingLog> log_;
    autoPtr<particleForceLog> forceLogFile_;

    void allocate(int maxTag);
    labelList heldAnywhere(const int maxTag) const;
    void locate(int maxTag);
    tmp<scalarField> solidVolume
    (
        const boolList& use,
        const UList<point>& x,
        const UList<scalar>& r,
        const labelList& cells
    ) const;
    tmp<scalarField> voidfractionOf(const scalarField& solidVolume) const;
    void computeVoidfraction(int maxTag, bool shiftOldTime);

    //- Advance LIGGGHTS n steps, inserting the batches due in them
    void runDem(label n);
    void computeForces(int maxTag);
    void logParticleForces(const UList<particleSample>& held);
    void sumFluidSource();

public:

    demCoupling
    (
        const IOdictionary& dict,
        const volVectorField& U,
        const surfaceScalarField& phi,
        const volScalarField& p,
        volScalarField& voidfraction,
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
    //  the force models' per-particle state (Basset history) beside it
    void writeRestart(const fileName& file);

    // Exchange fields for the fluid, kinematic (divided by rhoF)
    const volScalarField& Ksl() const { return Ksl_; }
    const volVectorField& KslUs() const { return KslUs_; }
    const volVectorField& fReaction() const { return fReaction_; }

    vansForm form() const { return form_; }
    label demSteps() const { return demSteps_; }
    label nParticles() const { return nParticles_; }
    label nLost() const { return nLost_; }
    label nNonFinite() const { return nNonFinite_; }
    //- Particles that appeared (disappeared) in this coupling step
    label nInserted() const { return nInserted_; }
    label nRemoved() const { return nRemoved_; }
    scalar rawMinVoidfraction() const { return rawMinVoidfraction_; }
    label rawMinCell() const { return rawMinCell_; }
    scalar voidfractionMin() const { return voidfractionMin_; }
    const phaseTimes& times() const { return times_; }
};

} // namespace Foam

#endif
